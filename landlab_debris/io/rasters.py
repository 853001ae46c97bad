"""Rasters in and out: a DEM to a RasterModelGrid, node fields back to the DEM's format.

ESRI ASCII grids (``.asc``) and GeoTIFF (``.tif``, ``.tiff``) are read and
written with `rasterio <https://rasterio.readthedocs.io>`_ (GDAL), which keeps
the coordinate reference system (a GeoTIFF's own, an ASCII grid's ``.prj``
file) and the affine transform. A raster's pixels are the grid's cells: the
node of each cell is at the pixel centre, so a raster of ``nrows x ncols``
pixels of size ``dx`` becomes a ``RasterModelGrid((nrows, ncols), dx)`` whose
lower-left node is half a pixel inside the raster's lower-left corner. Rows
are stored top-down in a raster and bottom-up in Landlab; the functions here
flip them.

:func:`read_raster` reads one band; :func:`grid_from_dem` makes the grid and
closes its NODATA nodes; :func:`values_at_nodes` reads another raster onto
that grid after checking that it covers the same pixels;
:func:`write_raster` writes a node field in the DEM's format, CRS and
transform.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["GeoRaster", "read_raster", "grid_from_dem", "raster_of_grid", "values_at_nodes",
           "write_raster", "metric_crs", "DRIVERS", "NODATA"]

#: Driver (GDAL name) of each file suffix written; other suffixes are read if GDAL can.
DRIVERS = {".asc": "AAIGrid", ".tif": "GTiff", ".tiff": "GTiff"}

#: The NODATA value written.
NODATA = -9999.0


@dataclass(frozen=True)
class GeoRaster:
    """One band of a raster, with rows bottom-up as on a Landlab grid.

    Attributes
    ----------
    values : ndarray of float, shape (nrows, ncols)
        Row 0 is the southern (lowest-y) row; NODATA pixels are NaN.
    transform : affine.Affine
        The raster's own transform (top-left corner, pixel size).
    crs : rasterio.crs.CRS or None
        The coordinate reference system, if the file had one.
    driver : str
        GDAL driver of the file: ``"AAIGrid"`` or ``"GTiff"`` (or another).
    path : pathlib.Path
        The file read.
    nodata : ndarray of bool or None
        The pixels the file declares NODATA (rows bottom-up), as read by
        :func:`read_raster`; None (a raster built in code) means that every
        NaN is NODATA. A NaN outside this mask is a bad value, not a hole.
    """

    values: np.ndarray
    transform: object
    crs: object
    driver: str
    path: Path
    nodata: object = None

    @property
    def missing(self):
        """The NODATA pixels (declared, or every NaN when none are declared)."""
        if self.nodata is None:
            return ~np.isfinite(self.values)
        return np.asarray(self.nodata, dtype=bool)

    @property
    def shape(self):
        """(nrows, ncols)."""
        return self.values.shape

    @property
    def spacing(self):
        """Pixel size (m)."""
        return abs(float(self.transform.a))

    @property
    def xy_of_lower_left(self):
        """Coordinates of the centre of the lower-left pixel: the grid's first node."""
        t = self.transform
        nrows = self.values.shape[0]
        return (float(t.c + 0.5 * t.a), float(t.f + (nrows - 0.5) * t.e))

    @property
    def suffix(self):
        """File suffix of this raster's format (``.asc`` or ``.tif``)."""
        return ".asc" if self.driver == "AAIGrid" else ".tif"


def read_raster(path):
    """Read the first band of a raster file.

    Parameters
    ----------
    path : str or path-like
        An ESRI ASCII grid or a GeoTIFF (any single-band raster GDAL reads).

    Returns
    -------
    GeoRaster

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    ValueError
        If GDAL cannot read it, or its pixels are rotated or not square.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "dem.asc").write_text(
    ...     "ncols 3\\nnrows 2\\nxllcorner 100\\nyllcorner 200\\ncellsize 10\\n"
    ...     "NODATA_value -9999\\n1 2 3\\n4 5 -9999\\n")
    >>> dem = read_raster(folder / "dem.asc")
    >>> dem.shape, dem.spacing, dem.xy_of_lower_left
    ((2, 3), 10.0, (105.0, 205.0))
    >>> dem.values  # bottom row first, NODATA as NaN
    array([[  4.,   5.,  nan],
           [  1.,   2.,   3.]])
    """
    import rasterio
    from rasterio.errors import RasterioIOError

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such file: {path}")
    try:
        with rasterio.open(path) as src:
            band = src.read(1, masked=True).astype(float)
            transform = src.transform
            crs = src.crs
            driver = src.driver
    except RasterioIOError as error:
        raise ValueError(f"not a raster GDAL can read: {path} ({error})") from None
    # a NaN that the file does not declare NODATA stays NaN but not missing:
    # the component refuses it, where the DEM makes it a wall otherwise
    declared = np.ma.getmaskarray(band)[::-1].copy()
    if transform.b != 0.0 or transform.d != 0.0:
        raise ValueError(f"{path}: rotated rasters are not supported")
    if not math.isclose(abs(transform.a), abs(transform.e), rel_tol=1e-9):
        raise ValueError(f"{path}: pixels must be square (got {abs(transform.a)} by "
                         f"{abs(transform.e)})")
    if transform.e > 0.0:
        raise ValueError(f"{path}: rows must run from north to south")
    sidecar = path.with_suffix(".prj")
    if crs is None and sidecar.is_file():  # GDAL reads a .prj beside an ASCII grid, not a TIFF
        from rasterio.crs import CRS
        from rasterio.errors import CRSError

        try:
            crs = CRS.from_wkt(sidecar.read_text())
        except CRSError as error:
            raise ValueError(f"{sidecar}: not a CRS GDAL understands ({error})") from None
    values = np.ma.filled(band, np.nan)[::-1].copy()
    return GeoRaster(values=values, transform=transform, crs=crs, driver=driver, path=path,
                     nodata=declared)


def metric_crs(crs, name):
    """A CRS whose x and y are in metres, as a rasterio CRS (None stays None).

    The grid's spacing, the speeds and volumes are in metres, so a CRS in
    feet or degrees would mislabel every output: it is refused rather than
    silently written beside coordinates that are not its own.

    Parameters
    ----------
    crs : optional
        Anything rasterio's ``CRS.from_user_input`` takes (``"EPSG:32610"``,
        a WKT, a rasterio or pyproj CRS), or None.
    name : str
        Where it came from (a raster's path, a case key), for the message.

    Returns
    -------
    rasterio.crs.CRS or None

    Raises
    ------
    ValueError
        If it is not a CRS, or its horizontal unit is not the metre.

    Examples
    --------
    >>> metric_crs("EPSG:32610", "dem.tif").to_epsg()
    32610
    >>> metric_crs("EPSG:2927", "dem.tif")
    Traceback (most recent call last):
    ValueError: dem.tif: the CRS NAD83(HARN) / Washington South (ftUS) has x and y in US survey foot, not metres: reproject the rasters to a CRS in metres (e.g. with gdalwarp -t_srs)
    """
    from pyproj import CRS as ProjCRS
    from pyproj.exceptions import CRSError as ProjCRSError
    from rasterio.crs import CRS

    if crs is None:
        return None
    try:
        wkt = crs.to_wkt() if hasattr(crs, "to_wkt") else crs
        proj = ProjCRS.from_user_input(wkt)
    except (ProjCRSError, TypeError) as error:
        raise ValueError(f"{name}: not a CRS ({error})") from None
    horizontal = proj.sub_crs_list[0] if proj.is_compound else proj
    units = {axis.unit_name for axis in horizontal.axis_info
             if axis.direction in ("east", "north", "west", "south")}
    factors = {axis.unit_conversion_factor for axis in horizontal.axis_info
               if axis.direction in ("east", "north", "west", "south")}
    if not horizontal.is_projected or factors != {1.0}:
        unit = ", ".join(sorted(units)) or "unknown units"
        raise ValueError(f"{name}: the CRS {proj.name} has x and y in {unit}, not metres: "
                         f"reproject the rasters to a CRS in metres (e.g. with gdalwarp "
                         f"-t_srs)")
    return crs if isinstance(crs, CRS) else CRS.from_wkt(proj.to_wkt())


def grid_from_dem(dem, *, edges="open"):
    """A RasterModelGrid of the DEM's pixels, with ``topographic__elevation`` and NODATA closed.

    Parameters
    ----------
    dem : GeoRaster
        From :func:`read_raster`.
    edges : {"open", "closed"}, optional
        Status of the nodes on the raster's outer edge: open (flow leaves
        the grid there, ``FIXED_VALUE``) or closed (walls).

    Returns
    -------
    RasterModelGrid
        Its nodes at the pixel centres; NODATA nodes (:attr:`GeoRaster.missing`)
        are closed and keep the value :data:`NODATA` as elevation (the
        component never reads it). A NaN the file does not declare NODATA is
        kept as NaN at an open node, for the component to refuse.

    Examples
    --------
    >>> import numpy as np
    >>> from affine import Affine
    >>> from landlab import NodeStatus
    >>> values = np.array([[1.0, 2.0, 3.0], [4.0, np.nan, 6.0], [7.0, 8.0, 9.0]])
    >>> dem = GeoRaster(values, Affine(10.0, 0, 0, 0, -10.0, 30.0), None, "GTiff", None)
    >>> grid = grid_from_dem(dem)
    >>> float(grid.x_of_node[0]), float(grid.y_of_node[0])
    (5.0, 5.0)
    >>> bool(grid.status_at_node[4] == NodeStatus.CLOSED)
    True
    """
    from landlab import NodeStatus, RasterModelGrid

    if edges not in ("open", "closed"):
        raise ValueError(f"edges: must be 'open' or 'closed', got {edges!r}")
    nrows, ncols = dem.shape
    if nrows < 3 or ncols < 3:
        raise ValueError(f"a DEM needs at least 3 x 3 pixels, got {nrows} x {ncols}")
    grid = RasterModelGrid((nrows, ncols), xy_spacing=dem.spacing,
                           xy_of_lower_left=dem.xy_of_lower_left)
    z = dem.values.ravel().copy()
    missing = dem.missing.ravel()
    if np.all(missing):
        raise ValueError("the DEM has no valid pixel")
    z[missing] = NODATA
    grid.add_field("topographic__elevation", z, at="node")
    if edges == "closed":
        grid.set_closed_boundaries_at_grid_edges(True, True, True, True)
    grid.status_at_node[missing] = NodeStatus.CLOSED
    return grid


def raster_of_grid(grid, name="topographic__elevation", *, crs=None, driver="AAIGrid"):
    """A node field of a raster grid as a :class:`GeoRaster`: the template to write rasters.

    The inverse of :func:`grid_from_dem`: each node becomes the centre of a
    pixel, closed nodes become NODATA.

    Parameters
    ----------
    grid : RasterModelGrid
        With square cells.
    name : str, optional
        The node field.
    crs : optional
        Coordinate reference system (anything rasterio's ``CRS.from_user_input``
        takes, e.g. ``"EPSG:32610"``).
    driver : {"AAIGrid", "GTiff"}, optional
        The format that :attr:`GeoRaster.suffix` names.

    Returns
    -------
    GeoRaster

    Examples
    --------
    >>> from landlab import RasterModelGrid
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0, xy_of_lower_left=(5.0, 5.0))
    >>> _ = grid.add_zeros("topographic__elevation", at="node")
    >>> raster = raster_of_grid(grid, driver="GTiff")
    >>> raster.transform.c, raster.transform.f, raster.suffix
    (0.0, 30.0, '.tif')
    >>> grid_from_dem(raster).x_of_node[:2]
    array([  5.,  15.])
    """
    from affine import Affine
    from landlab import NodeStatus
    from rasterio.crs import CRS

    nrows, ncols = grid.shape
    dx = float(grid.dx)
    x0 = float(grid.x_of_node[0]) - 0.5 * dx
    top = float(grid.y_of_node[-1]) + 0.5 * dx
    values = np.array(grid.at_node[name], dtype=float)
    values[grid.status_at_node == NodeStatus.CLOSED] = np.nan
    return GeoRaster(values=values.reshape(nrows, ncols), transform=Affine(dx, 0.0, x0, 0.0,
                                                                           -dx, top),
                     crs=None if crs is None else CRS.from_user_input(crs), driver=driver,
                     path=None)


def values_at_nodes(raster, dem):
    """The values of ``raster`` at the nodes of the grid made from ``dem``.

    Parameters
    ----------
    raster, dem : GeoRaster

    Returns
    -------
    ndarray
        One value per node (NaN where ``raster`` has NODATA).

    Raises
    ------
    ValueError
        If the raster's shape, pixel size or origin differ from the DEM's.
    """
    if raster.shape != dem.shape:
        raise ValueError(f"shape {raster.shape[0]} x {raster.shape[1]} differs from the DEM's "
                         f"{dem.shape[0]} x {dem.shape[1]}")
    if not (math.isclose(raster.spacing, dem.spacing, rel_tol=1e-9)
            and np.allclose(raster.xy_of_lower_left, dem.xy_of_lower_left,
                            rtol=0.0, atol=1e-6 * dem.spacing)):
        raise ValueError("pixel size or origin differs from the DEM's")
    return raster.values.ravel().copy()


def write_raster(path, values, dem, *, closed=None):
    """Write one value per node as a raster in the format, CRS and transform of ``dem``.

    Parameters
    ----------
    path : str or path-like
        The file; its suffix should be ``dem.suffix``.
    values : array_like
        One value per node of the grid made from ``dem``.
    dem : GeoRaster
        The template.
    closed : array_like of bool, optional
        Nodes written as NODATA (as are NaN values).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import rasterio

    path = Path(path)
    nrows, ncols = dem.shape
    data = np.array(values, dtype=float).reshape(nrows, ncols)
    if closed is not None:
        data[np.asarray(closed, dtype=bool).reshape(nrows, ncols)] = np.nan
    data = np.where(np.isfinite(data), data, NODATA)[::-1]
    driver = DRIVERS.get(path.suffix.lower(), "GTiff")
    options = ({"compress": "deflate"} if driver == "GTiff"
               else {"SIGNIFICANT_DIGITS": "8"})
    with rasterio.open(path, "w", driver=driver, height=nrows, width=ncols, count=1,
                       dtype="float32" if driver == "GTiff" else "float64", crs=dem.crs,
                       transform=dem.transform, nodata=NODATA, **options) as dst:
        dst.write(data.astype(dst.dtypes[0]), 1)
    return path
