"""Inputs and outputs: NetCDF recording (CF-1.8), rasters, summaries, plots.

:mod:`.netcdf` records runs and writes CF NetCDF, :mod:`.rasters` reads and
writes ESRI ASCII and GeoTIFF rasters with their CRS, :mod:`.summary`
reduces a run to figures (runout, volumes, the flow path) and :mod:`.plot`
draws maps, time series and animations. The NetCDF functions are also here,
where they were before the package had folders
(``from landlab_debris.io import write_netcdf``).
"""

from .netcdf import (  # noqa: F401
    DEFAULT_FIELDS,
    GRID_MAPPING,
    Recorder,
    cf_crs,
    global_attributes,
    map_coordinates,
    map_variables,
    run_and_record,
    write_netcdf,
)

__all__ = ["Recorder", "run_and_record", "write_netcdf", "DEFAULT_FIELDS", "GRID_MAPPING",
           "cf_crs", "map_coordinates", "map_variables", "global_attributes"]
