"""Write the example case's rasters: a synthetic valley and a landslide, as ESRI ASCII grids.

Run from the repository root (it overwrites the files in ``examples/valley/``)::

    python examples/make_valley.py [FOLDER]

It writes ``dem.asc`` (surface elevation), ``soil.asc`` (soil depth) and
``release.asc`` (the landslide's thickness) from
:func:`landlab_debris.workflows.synthetic.valley` and :func:`~landlab_debris.workflows.synthetic.landslide`;
``examples/valley/case.toml`` runs on them: ``landlab-debris run examples/valley/case.toml``.
"""

import sys
from pathlib import Path

from landlab_debris.io.rasters import raster_of_grid, write_raster
from landlab_debris.workflows.synthetic import landslide, valley

#: Terrain and landslide of the example (a smaller demo valley).
SHAPE = (80, 40)
SPACING = 5.0
LANDSLIDE = {"centre": (97.5, 330.0), "radius": (30.0, 40.0), "depth": 3.0}


def make(folder):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    grid = valley(SHAPE, SPACING)
    landslide(grid, LANDSLIDE["centre"], LANDSLIDE["radius"], LANDSLIDE["depth"])
    # the outer edge is left open in the case file; close it here so that the
    # DEM's NODATA frame keeps the valley's walls
    template = raster_of_grid(grid)
    closed = grid.status_at_node == 4
    for stem, name in (("dem", "topographic__elevation"), ("soil", "soil__depth"),
                       ("release", "debris_flow__release_thickness")):
        write_raster(folder / f"{stem}.asc", grid.at_node[name], template, closed=closed)
    return folder


if __name__ == "__main__":
    make(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent / "valley")
