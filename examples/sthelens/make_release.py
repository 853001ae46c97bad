"""Write release.asc, the St. Helens 2021 failure as a release thickness (m, >= 0).

The mapped failure (landslide_depth.asc) is an elevation change: negative on
the 30 nodes that failed (-1.2 to -15.7 m) and NODATA everywhere else. A
release thickness is the opposite: the depth of soil that fails, positive on
the slide and 0 elsewhere. This script flips the sign and writes 0 where the
source has NODATA (ground that did not fail), keeping the header (the same
pixels as dem.asc). Run it from anywhere:

    python examples/sthelens/make_release.py

It needs only numpy, so that the conversion can be read and checked in a few
lines.
"""

from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
HEADER_LINES = 6


def read_ascii(path):
    """The header lines and the values (rows top-down) of an ESRI ASCII grid."""
    lines = path.read_text().splitlines()
    header = lines[:HEADER_LINES]
    keys = {line.split()[0].lower(): line.split()[1] for line in header}
    return header, float(keys["nodata_value"]), np.loadtxt(lines[HEADER_LINES:], ndmin=2)


def release_from_change(change, nodata):
    """The failure depth (m) from a DEM of difference of the failure: -change, 0 off it.

    >>> release_from_change(np.array([[-9999.0, -2.5], [0.0, -1.0]]), -9999.0).tolist()
    [[0.0, 2.5], [0.0, 1.0]]
    """
    failed = (change != nodata) & (change < 0.0)
    return np.where(failed, -change, 0.0)


def main():
    header, nodata, change = read_ascii(HERE / "landslide_depth.asc")
    release = release_from_change(change, nodata)
    rows = "\n".join(" ".join(f"{v:.5g}" for v in row) for row in release)
    (HERE / "release.asc").write_text("\n".join(header) + "\n" + rows + "\n")
    cell = float(header[4].split()[1])
    print(f"release.asc: {int(np.count_nonzero(release))} nodes, "
          f"{release.max():.2f} m at most, {release.sum() * cell ** 2:,.0f} m3")


if __name__ == "__main__":
    main()
