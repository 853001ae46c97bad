r"""Generated terrain for demonstrations, tests and benchmarks: no data files needed.

:func:`valley` builds a valley that drains towards the bottom (low-y) edge of
a raster: steep side slopes, a channel whose gradient eases from steep
upstream to gentle on a fan at the outlet, and a layer of soil.
:func:`landslide` marks a patch of that soil as failing, in
``debris_flow__release_thickness``.

The channel bed follows a gradient that changes smoothly from ``fan_gradient``
at the outlet to ``channel_gradient`` upstream,

.. math::

    \frac{dz_0}{dy} = s_f + \frac{s_c - s_f}{2}
    \left(1 + \tanh\frac{y - y_b}{w}\right),

where :math:`y_b` is the distance of the break in slope from the outlet edge
and :math:`w` the width of the transition. Across the valley the surface
rises with the side slope angle :math:`\theta` from the edge of a flat floor
of width :math:`b` (``"V"``: :math:`b = 0`) or along a circular-looking
parabola (``"U"``), and the side slopes fade out on the fan so that the flow
can spread there.
"""

import math

import numpy as np
from landlab import NodeStatus, RasterModelGrid

__all__ = ["valley", "landslide"]

_RELEASE = "debris_flow__release_thickness"


def _channel_profile(y, channel_gradient, fan_gradient, break_distance, transition):
    """Elevation of the channel axis above the outlet edge (m), with y from the outlet."""
    w = transition
    ds = channel_gradient - fan_gradient

    def log_cosh(u):
        # log(cosh(u)) without overflow for large |u|
        u = np.abs(u)
        return u + np.log1p(np.exp(-2.0 * u)) - math.log(2.0)

    integral = y + w * (log_cosh((y - break_distance) / w) - log_cosh(-break_distance / w))
    return fan_gradient * y + 0.5 * ds * integral


def valley(
    shape=(120, 60),
    spacing=5.0,
    *,
    side_slope=33.0,
    channel_gradient=0.2,
    fan_gradient=0.05,
    fan_length=None,
    transition=None,
    cross_section="V",
    floor_width=None,
    soil_depth=1.0,
    outlet_elevation=0.0,
):
    """A valley draining towards the bottom (low-y) edge of a new raster.

    Parameters
    ----------
    shape : tuple of int, optional
        Number of node rows (along the valley, y) and columns (across, x).
    spacing : float, optional
        Node spacing (m).
    side_slope : float, optional
        Angle of the valley sides (degrees), on the upstream part of the
        valley; the sides fade out on the fan.
    channel_gradient : float, optional
        Longitudinal gradient of the channel upstream (m/m).
    fan_gradient : float, optional
        Longitudinal gradient of the fan at the outlet (m/m).
    fan_length : float, optional
        Distance (m) from the outlet edge to the break in slope between the
        fan and the steep channel; defaults to a quarter of the valley length.
    transition : float, optional
        Length scale (m) of the change of gradient at the break; defaults to
        a tenth of the valley length.
    cross_section : {"V", "U"}, optional
        A V-shaped valley (straight sides meeting at the axis, or at the edges
        of a flat floor of ``floor_width``) or a U-shaped one (sides that
        steepen away from the axis to ``side_slope`` at the valley edge).
    floor_width : float, optional
        Width (m) of the flat valley floor of a "V" valley; defaults to zero
        (a true V). Ignored for "U".
    soil_depth : float or array_like, optional
        Thickness of soil (m) on every node, or one value per node. It is
        part of ``topographic__elevation``, the surface; the bedrock lies
        ``soil_depth`` below it.
    outlet_elevation : float, optional
        Elevation of the channel axis at the outlet edge (m).

    Returns
    -------
    RasterModelGrid
        With node fields ``topographic__elevation`` and ``soil__depth``, the
        left, right and top edges closed (corners included) and the bottom
        edge open (an outlet, ``NodeStatus.FIXED_VALUE``).

    Examples
    --------
    >>> from landlab import NodeStatus
    >>> from landlab_debris.synthetic import valley
    >>> grid = valley((40, 20), 5.0, soil_depth=1.5)
    >>> z = grid.at_node["topographic__elevation"].reshape(grid.shape)
    >>> bool(z[-1, 10] > z[0, 10])  # the top of the valley is higher
    True
    >>> bool(z[20, 0] > z[20, 10])  # the sides are higher than the axis
    True
    >>> float(grid.at_node["soil__depth"].max())
    1.5
    >>> bool(grid.status_at_node[grid.nodes_at_bottom_edge[5]] == NodeStatus.FIXED_VALUE)
    True
    >>> bool(grid.status_at_node[grid.nodes_at_top_edge[5]] == NodeStatus.CLOSED)
    True
    """
    if len(shape) != 2 or min(shape) < 3:
        raise ValueError(f"shape: expected (rows, columns), each >= 3, got {shape!r}")
    if not spacing > 0.0:
        raise ValueError(f"spacing: must be > 0, got {spacing}")
    if not 0.0 <= side_slope < 90.0:
        raise ValueError(f"side_slope: must be in [0, 90) degrees, got {side_slope}")
    if cross_section not in ("V", "U"):
        raise ValueError(f"cross_section: must be 'V' or 'U', got {cross_section!r}")

    grid = RasterModelGrid(shape, xy_spacing=spacing)
    length = (shape[0] - 1) * spacing
    width = (shape[1] - 1) * spacing
    if fan_length is None:
        fan_length = 0.25 * length
    if transition is None:
        transition = 0.1 * length
    if not transition > 0.0:
        raise ValueError(f"transition: must be > 0, got {transition}")

    x = grid.x_of_node - 0.5 * width
    y = grid.y_of_node - grid.y_of_node.min()
    axis = outlet_elevation + _channel_profile(y, channel_gradient, fan_gradient, fan_length,
                                               transition)

    tan_side = math.tan(math.radians(side_slope))
    half = 0.5 * width
    if cross_section == "V":
        floor = 0.0 if floor_width is None else 0.5 * float(floor_width)
        lateral = tan_side * np.maximum(np.abs(x) - floor, 0.0)
    else:
        # z = tan(theta) x^2 / (2 half): slope tan(theta) at the valley edge
        lateral = tan_side * x**2 / (2.0 * half)
    # The sides fade out on the fan (a tenth of their height remains, enough to
    # keep the flow off the closed side edges), in step with the channel gradient.
    steep = 0.5 * (1.0 + np.tanh((y - fan_length) / transition))
    lateral *= 0.1 + 0.9 * steep

    soil = np.broadcast_to(np.asarray(soil_depth, dtype=float), (grid.number_of_nodes,))
    if np.any(~np.isfinite(soil)) or np.any(soil < 0.0):
        raise ValueError("soil_depth: must be finite and >= 0")
    grid.add_field("topographic__elevation", axis + lateral + soil, at="node")
    grid.add_field("soil__depth", soil.copy(), at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    # the side walls reach down to the outlet: its corner nodes are closed too
    bottom = grid.nodes_at_bottom_edge
    grid.status_at_node[[bottom[0], bottom[-1]]] = NodeStatus.CLOSED
    return grid


def landslide(grid, centre, radius, depth):
    """Mark a patch of soil as failing: write ``debris_flow__release_thickness``.

    The release is a paraboloid over a disc or an ellipse, ``depth`` at the
    centre and tapering to zero at the rim,
    ``depth * (1 - (dx / rx)**2 - (dy / ry)**2)``, on core nodes only.
    Where a field ``debris_flow__release_thickness`` exists already, the
    larger of the two thicknesses is kept, so that several landslides can be
    marked one after the other. Where the release would be thicker than the
    soil, ``soil__depth`` and ``topographic__elevation`` are raised by the
    difference (the bedrock stays where it is), so that the release never
    exceeds the soil.

    Parameters
    ----------
    grid : RasterModelGrid
        With node fields ``topographic__elevation`` and ``soil__depth``.
    centre : tuple of float
        (x, y) of the centre of the landslide (m), in grid coordinates.
    radius : float or tuple of float
        Radius (m), or the semi-axes (rx, ry) of an ellipse along x and y.
    depth : float
        Release thickness at the centre (m), > 0.

    Returns
    -------
    ndarray
        The field ``debris_flow__release_thickness``.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.synthetic import landslide, valley
    >>> grid = valley((40, 20), 5.0, soil_depth=1.0)
    >>> release = landslide(grid, (45.0, 150.0), 20.0, 3.0)
    >>> float(release.max())
    3.0
    >>> bool(np.all(release <= grid.at_node["soil__depth"]))
    True
    >>> bool(np.all(release[grid.boundary_nodes] == 0.0))
    True
    >>> int(np.count_nonzero(release))
    45
    """
    for name in ("topographic__elevation", "soil__depth"):
        if name not in grid.at_node:
            raise ValueError(f"{name}: required node field is missing from the grid")
    if not depth > 0.0:
        raise ValueError(f"depth: must be > 0, got {depth}")
    rx, ry = (radius, radius) if np.isscalar(radius) else radius
    if not (rx > 0.0 and ry > 0.0):
        raise ValueError(f"radius: must be > 0, got {radius!r}")
    cx, cy = centre

    r2 = ((grid.x_of_node - cx) / rx) ** 2 + ((grid.y_of_node - cy) / ry) ** 2
    new = np.where(r2 < 1.0, depth * (1.0 - r2), 0.0)
    not_core = np.ones(grid.number_of_nodes, dtype=bool)
    not_core[grid.core_nodes] = False
    new[not_core] = 0.0

    if _RELEASE in grid.at_node:
        release = grid.at_node[_RELEASE]
        np.maximum(release, new, out=release)
    else:
        release = grid.add_field(_RELEASE, new, at="node")

    soil = grid.at_node["soil__depth"]
    excess = np.maximum(release - soil, 0.0)
    soil += excess
    grid.at_node["topographic__elevation"] += excess
    return release
