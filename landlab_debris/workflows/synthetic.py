r"""Generated terrain for demonstrations, tests and benchmarks: no data files needed.

:func:`valley` builds a valley that drains towards the bottom (low-y) edge of
a raster: steep side slopes, a channel whose gradient eases from steep
upstream to gentle on a fan at the outlet, and a layer of soil.
:func:`landslide` marks a patch of that soil as failing, in
``debris_flow__release_thickness``. :func:`catchment` builds the kind of
catchment of the paper's field case (docs/model.md Section 11): steep upper
branches joining a gentler lower channel that opens onto a fan, with the node
field ``catchment__zone`` saying which part each node belongs to.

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

# The zones are a field that the summaries read too: defined with the fields.
from ..grid.fields import BRANCH, CHANNEL, FAN, HILLSLOPE, RELEASE, ZONE, ZONES

__all__ = ["valley", "landslide", "catchment", "HILLSLOPE", "BRANCH", "CHANNEL", "FAN",
           "ZONE", "ZONES"]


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
    >>> from landlab_debris.workflows.synthetic import valley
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
    >>> from landlab_debris.workflows.synthetic import landslide, valley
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

    if RELEASE in grid.at_node:
        release = grid.at_node[RELEASE]
        np.maximum(release, new, out=release)
    else:
        release = grid.add_field(RELEASE, new, at="node")

    soil = grid.at_node["soil__depth"]
    excess = np.maximum(release - soil, 0.0)
    soil += excess
    grid.at_node["topographic__elevation"] += excess
    return release


def _segment_distance(px, py, ax, ay, bx, by):
    """Distance of points from the segment A-B, and the position t (0-1) of the closest point."""
    ux, uy = bx - ax, by - ay
    t = np.clip(((px - ax) * ux + (py - ay) * uy) / (ux * ux + uy * uy), 0.0, 1.0)
    return np.hypot(px - ax - t * ux, py - ay - t * uy), t


def catchment(
    shape=(72, 48),
    spacing=10.0,
    *,
    branches=3,
    branch_gradient=0.27,
    channel_gradient=0.09,
    fan_gradient=0.05,
    channel_length=None,
    fan_length=None,
    floor_width=None,
    side_gradient=(0.4, 0.9),
    side_width=None,
    front_gradient=None,
    slope_soil=1.0,
    floor_soil=2.0,
    fan_soil=0.5,
    outlet_elevation=0.0,
):
    r"""A branching steep valley opening onto a fan, on a new raster.

    The kind of catchment of the paper's field case (docs/model.md Section
    11: upper branches of gradient 0.27-0.28, a lower channel of 0.09, a fan
    through the town): ``branches`` straight upper branches of gradient
    ``branch_gradient`` (along their own length) meet at a junction and
    continue as one lower channel of gradient ``channel_gradient`` down to
    the valley mouth, below which a conical fan of gradient ``fan_gradient``
    (radially from the mouth) reaches the open bottom (low-y) edge.

    Each channel has a flat floor ``floor_width`` wide. Away from it the side
    slopes rise with a gradient that steepens with the distance :math:`d`
    from the floor's edge, from :math:`g_0` to :math:`g_1` (``side_gradient``)
    over ``side_width`` :math:`W`, and stays :math:`g_1` beyond,

    .. math::

        z = z_{axis} + g_0 d + \frac{g_1 - g_0}{2 W} \min(d, W)^2
            + g_1 \max(d - W, 0)

    (the lowest of the values given by the channel segments, so that ridges
    form between the branches). The mountain front along the valley mouth
    rises at ``front_gradient`` from the fan's edge. The surface follows these
    gradients exactly; the bedrock lies ``soil__depth`` below it.

    Parameters
    ----------
    shape : tuple of int, optional
        Number of node rows (y, along the valley) and columns (x), each >= 12.
    spacing : float, optional
        Node spacing (m).
    branches : {2, 3}, optional
        Number of upper branches.
    branch_gradient, channel_gradient, fan_gradient : float, optional
        Gradients (m/m) of the upper branches, the lower channel and the fan.
    channel_length : float, optional
        Length (m) of the lower channel, from the valley mouth to the
        junction; defaults to 30 % of the grid's length.
    fan_length : float, optional
        Distance (m) from the outlet edge to the valley mouth; defaults to
        25 % of the grid's length.
    floor_width : float, optional
        Width (m) of the flat floor of every channel; defaults to two node
        spacings.
    side_gradient : float or tuple of float, optional
        Gradient of the side slopes at the floor's edge and far from it,
        ``(g0, g1)``; a single number for a constant gradient. Both must be
        steeper than ``branch_gradient``.
    side_width : float, optional
        Distance (m) over which the side slopes steepen from g0 to g1;
        defaults to a fifth of the grid's width.
    front_gradient : float, optional
        Gradient of the mountain front beside the valley mouth; defaults to
        g0, so that soil released from slopes steeper than that lands in the
        valley rather than straight on the fan.
    slope_soil, floor_soil, fan_soil : float, optional
        Thickness of soil (m, >= 0) on the slopes and ridges, on the channel
        floors, and on the fan.
    outlet_elevation : float, optional
        Elevation (m) of the fan where its axis meets the outlet edge; the
        surface at the valley mouth is ``outlet_elevation + fan_gradient *
        fan_length``.

    Returns
    -------
    RasterModelGrid
        With node fields ``topographic__elevation`` and ``soil__depth`` (m),
        and ``catchment__zone`` (int8): :data:`HILLSLOPE` (0), :data:`BRANCH`
        (1: floor of an upper branch), :data:`CHANNEL` (2: floor of the lower
        channel) and :data:`FAN` (3: below the valley mouth). The valley
        mouth is the line ``y = fan_length`` (the lowest y of the non-fan
        nodes is one spacing above the highest fan row). The left, right and
        top edges are closed, the bottom edge beyond the fan is open
        (``NodeStatus.FIXED_VALUE``), its corners closed.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab_debris.workflows.synthetic import BRANCH, CHANNEL, FAN, ZONE, catchment
    >>> grid = catchment((40, 30), 10.0, branches=2)
    >>> zone = grid.at_node[ZONE]
    >>> sorted(set(zone.tolist()))
    [0, 1, 2, 3]
    >>> z = grid.at_node["topographic__elevation"]
    >>> bool(np.all(np.isfinite(z)) and np.all(grid.at_node["soil__depth"] >= 0.0))
    True
    >>> # the channel floor has thicker soil than the fan, and stands above it
    >>> soil = grid.at_node["soil__depth"]
    >>> float(soil[zone == CHANNEL].min()), float(soil[zone == FAN].max())
    (2.0, 0.5)
    >>> bool(z[zone == CHANNEL].min() > z[zone == FAN].max())
    True
    """
    if len(shape) != 2 or min(shape) < 12:
        raise ValueError(f"shape: expected (rows, columns), each >= 12, got {shape!r}")
    if not spacing > 0.0:
        raise ValueError(f"spacing: must be > 0, got {spacing}")
    if branches not in (2, 3):
        raise ValueError(f"branches: must be 2 or 3, got {branches!r}")
    for name, value in (("branch_gradient", branch_gradient),
                        ("channel_gradient", channel_gradient), ("fan_gradient", fan_gradient)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name}: must be > 0, got {value}")
    g0, g1 = (side_gradient, side_gradient) if np.isscalar(side_gradient) else side_gradient
    if not (branch_gradient < g0 <= g1 and math.isfinite(g1)):
        raise ValueError("side_gradient: must satisfy branch_gradient < g0 <= g1, "
                         f"got {side_gradient!r}")
    for name, value in (("slope_soil", slope_soil), ("floor_soil", floor_soil),
                        ("fan_soil", fan_soil)):
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"{name}: must be finite and >= 0, got {value}")

    grid = RasterModelGrid(shape, xy_spacing=spacing)
    length = (shape[0] - 1) * spacing
    width = (shape[1] - 1) * spacing
    fan_length = 0.25 * length if fan_length is None else float(fan_length)
    channel_length = 0.3 * length if channel_length is None else float(channel_length)
    half_floor = 0.5 * (2.0 * spacing if floor_width is None else float(floor_width))
    side_width = 0.2 * width if side_width is None else float(side_width)
    front_gradient = g0 if front_gradient is None else float(front_gradient)
    top = length - 3.0 * spacing  # the branches end three rows below the closed top edge
    if not (0.0 < fan_length and fan_length + channel_length < top - 2.0 * spacing):
        raise ValueError("fan_length and channel_length: the fan, the lower channel and "
                         "the branches must fit along the grid")
    if not (side_width > 0.0 and half_floor >= 0.0):
        raise ValueError("side_width must be > 0 and floor_width >= 0")

    x = grid.x_of_node
    y = grid.y_of_node
    xc = 0.5 * width
    mouth = fan_length
    junction = fan_length + channel_length
    z_mouth = outlet_elevation + fan_gradient * fan_length
    z_junction = z_mouth + channel_gradient * channel_length
    spread = 0.3 * width if branches == 3 else 0.25 * width
    heads = [xc - spread, xc, xc + spread] if branches == 3 else [xc - spread, xc + spread]

    def rise(d):
        d = np.maximum(d - half_floor, 0.0)
        near = np.minimum(d, side_width)
        return g0 * near + 0.5 * (g1 - g0) / side_width * near**2 + g1 * (d - near)

    # the lower channel, then each branch: axis elevation plus the side slopes
    d, t = _segment_distance(x, y, xc, mouth, xc, junction)
    surface = z_mouth + t * (z_junction - z_mouth) + rise(d)
    zone = np.where(d <= half_floor + 1e-9 * spacing, CHANNEL, HILLSLOPE).astype(np.int8)
    for hx in heads:
        run = math.hypot(hx - xc, top - junction)
        d, t = _segment_distance(x, y, xc, junction, hx, top)
        candidate = z_junction + t * branch_gradient * run + rise(d)
        floor = (d <= half_floor + 1e-9 * spacing) & (t > 0.0) & (candidate < surface)
        zone[floor] = BRANCH
        surface = np.minimum(surface, candidate)
    # the mountain front rises from the fan's edge along the mouth; the fan below
    edge = z_mouth - fan_gradient * np.abs(x - xc)
    surface = np.minimum(surface, edge + front_gradient * (y - mouth))
    below = y < mouth - 1e-9 * spacing
    surface[below] = z_mouth - fan_gradient * np.hypot(x[below] - xc, y[below] - mouth)
    zone[below] = FAN

    soil = np.where(zone == HILLSLOPE, slope_soil,
                    np.where(zone == FAN, fan_soil, floor_soil)).astype(float)
    grid.add_field("topographic__elevation", surface, at="node")
    grid.add_field("soil__depth", soil, at="node")
    grid.add_field(ZONE, zone, at="node")
    grid.set_closed_boundaries_at_grid_edges(True, True, True, False)
    bottom = grid.nodes_at_bottom_edge
    grid.status_at_node[[bottom[0], bottom[-1]]] = NodeStatus.CLOSED
    return grid
