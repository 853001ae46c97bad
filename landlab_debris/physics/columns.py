"""Soil and water taken off the top of the bed columns.

A bed column (:mod:`landlab_debris.solver.bed`) is the in-situ soil with a
loose deposit on top; each keeps its soil and free-water volumes, so that
what leaves the column is exact. :func:`take_from_column` is the uptake by a
flow, from the top layer alone (both exchange laws: :func:`.entrainment.erode`
and :func:`.erosion.exchange`); :func:`take_top` removes a given depth from
the top, loose deposit first (what another component took away, a release).
"""

from numba import njit


@njit(cache=True, inline="always")
def take_from_column(node, taken, layer_soil, layer_water, layer_volume, on_loose, bed):
    """Take ``taken`` m3 of soil from the top layer of the bed column at ``node``.

    The top layer (the loose deposit if ``on_loose``, else the in-situ soil
    under it) holds ``layer_soil`` m3 of soil with ``layer_water`` m3 of
    water in ``layer_volume`` m3; the soil goes with the same share of its
    water, and the bed surface (``bed.surface``, ``bed.thickness``) drops by
    the same share of the layer's thickness (``bed.erosion`` records it). A
    column eaten through to bedrock gives up its round-off too. ``bed`` is a
    :class:`.bundles.BedColumns`.

    Returns
    -------
    taken, water : float
        Soil and water (m3) that left the column.
    """
    thickness = bed.thickness
    surface = bed.surface
    erosion = bed.erosion
    bed_soil = bed.soil
    bed_water = bed.water
    loose = bed.loose
    loose_soil = bed.loose_soil
    loose_water = bed.loose_water
    fraction = taken / layer_soil
    water = fraction * layer_water
    drop = fraction * layer_volume / bed.cell_area
    if on_loose:
        loose_soil[node] -= taken
        loose_water[node] -= water
        loose[node] -= drop
        if fraction >= 1.0 - 1e-12:
            loose[node] = 0.0
            loose_soil[node] = 0.0
            loose_water[node] = 0.0
    bed_soil[node] -= taken
    bed_water[node] -= water
    drop = min(drop, thickness[node])
    thickness[node] -= drop
    surface[node] -= drop
    erosion[node] += drop
    if thickness[node] <= 0.0 or bed_soil[node] <= 0.0:
        # round-off of a column eaten to bedrock
        thickness[node] = 0.0
        taken += max(bed_soil[node], 0.0)
        water += max(bed_water[node], 0.0)
        bed_soil[node] = 0.0
        bed_water[node] = 0.0
        loose[node] = 0.0
        loose_soil[node] = 0.0
        loose_water[node] = 0.0
    return taken, water


@njit(cache=True)
def take_top(nodes, depth, thickness, elevation, soil, water, loose, loose_soil, loose_water,
             taken):
    """Remove ``depth[k]`` (m) from the top of the column at ``nodes[k]``; write what it held.

    ``thickness`` and ``elevation`` are the columns' thickness and top (m);
    ``soil``, ``water``, ``loose``, ``loose_soil`` and ``loose_water`` the
    bed's own arrays (:class:`landlab_debris.solver.bed.Bed`). Loose deposit
    goes first, then in-situ soil at its own concentration. ``taken`` (2,
    ``nodes.size``) receives the soil and the free water (m3) removed from
    each column.
    """
    soil_out = taken[0]
    water_out = taken[1]
    for k in range(nodes.size):
        node = nodes[k]
        d = min(depth[k], thickness[node])
        if d <= 0.0:
            continue
        from_loose = min(d, loose[node])
        s = 0.0
        w = 0.0
        if from_loose > 0.0:
            f = from_loose / loose[node]
            s += f * loose_soil[node]
            w += f * loose_water[node]
            loose_soil[node] -= f * loose_soil[node]
            loose_water[node] -= f * loose_water[node]
            loose[node] -= from_loose
            if loose[node] <= 1e-12 * thickness[node]:
                loose[node] = 0.0
                loose_soil[node] = 0.0
                loose_water[node] = 0.0
        rest = d - from_loose
        insitu = thickness[node] - loose[node] - from_loose
        if rest > 0.0 and insitu > 0.0:
            f = min(rest / insitu, 1.0)
            s += f * (soil[node] - loose_soil[node] - s)
            w += f * (water[node] - loose_water[node] - w)
        s = min(s, soil[node])
        w = min(w, water[node])
        soil[node] -= s
        water[node] -= w
        thickness[node] -= d
        elevation[node] -= d
        if thickness[node] <= 0.0:
            thickness[node] = 0.0
            s += soil[node]
            w += water[node]
            soil[node] = 0.0
            water[node] = 0.0
            loose[node] = 0.0
            loose_soil[node] = 0.0
            loose_water[node] = 0.0
        soil_out[k] = s
        water_out[k] = w
