r"""The bed on the grid: columns of static soil, one per node.

The bed is stable where it lies (docs/model.md Section 5): it never moves by
itself, whatever the slope. Its thickness is the grid's ``soil__depth`` and
its top is ``topographic__elevation``. Each column has two parts:

- the **in-situ** bed below, what ``soil__depth`` held before any flow: soil
  at the concentration it came with, and the free water of its pores
  (``bed_saturation`` of the pore space; the rest is air, or water held by
  suction, which no flow can use). Its strength is ``bed_critical_slope``;
- the **loose deposit** on top, left by flows: saturated (a particle that
  stops brings its soil and water) and as weak as ``critical_slope``.

Per node the columns keep the soil and free-water volumes of each part, so
that the budgets are exact. A static bed costs no particles.

Entrainment (docs/model.md Section 6a) is an exchange across the flow depth:
a moving particle of depth :math:`h` over an erodible bed takes up soil at

.. math::

    \frac{ds}{dt} = \frac{D}{h^2}\, V\, (c_{lim} - c), \qquad c < c_{lim},

i.e. a soil flux of :math:`(D/h)(c_{lim} - c)` per unit bed area under its
footprint :math:`V/h`, where D is the mixing coefficient (m2/s) and
:math:`c_{lim}` the most it can take up on the bed's slope :math:`S`:
Takahashi's equilibrium concentration :math:`c_{eq} = i_{cr}^{-1}(S)` of the
loose material, or less where the flow cannot set the bed moving. The top
layer of the bed, :math:`\delta` thick (``bed_layer_thickness``) at
concentration :math:`c_b`, gives way only if the flow mixed with it would be
diluted below :math:`c_{hold}`, the concentration whose critical slope (that
of the layer: ``bed_critical_slope`` for in-situ soil, ``critical_slope`` for
deposits) no longer holds it on the slope:

.. math::

    c_{lim} = \min\left(c_{eq},\;
    \frac{c_{hold} (h + \delta) - c_b \delta}{h}\right).

So a film much thinner than :math:`\delta` cannot erode a slope gentler than
the bed's critical slope, a deep flow erodes it towards :math:`c_{hold}`,
and a stronger bed loses less.
What it takes up brings the layer's free water with it and counts against the
same limit, so the eroded soil is bounded by the flow's own water; the bed
under it drops by the eroded thickness, and the particle's momentum is shared
with the material it picked up at rest. Nothing here depends on the particle
size, the nominal particle height or the node spacing.
"""

import math

import numpy as np
from numba import njit

from .particles import DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from ..physics.erosion import take_from_column
from ..physics.friction import concentration_of
from ..physics.integrate import HALTED, LEFT, MOVING, rest_speed_squared
from ..physics.kernel import wendland
from ..physics.terrain import INTERIOR, downhill_slope, node_of


class Bed:
    """Soil and free-water bookkeeping of the bed columns.

    Parameters
    ----------
    thickness : ndarray
        The grid's ``soil__depth`` (m), updated in place.
    cell_area : float
        Plan area of a node's cell (m2).
    max_concentration : float
        Soil concentration of in-situ soil and of soil added from outside.
    saturation : float
        Fraction of the in-situ pore space filled with free water.
    loose : ndarray, optional
        Thickness (m) of loose deposit at the top of each column (saturated,
        at ``max_concentration``), e.g. left by an earlier run.

    Examples
    --------
    >>> import numpy as np
    >>> bed = Bed(np.array([1.0, 2.0]), 4.0, 0.6, 0.5)
    >>> round(bed.soil_volume(), 12), round(bed.water_volume(), 12)
    (7.2, 2.4)
    """

    def __init__(self, thickness, cell_area, max_concentration, saturation, loose=None):
        self.cell_area = float(cell_area)
        self.max_concentration = float(max_concentration)
        self.saturation = float(saturation)
        # NODATA (NaN) is allowed at closed nodes: no bed there
        thickness = _finite(thickness)
        # thickness of loose deposit on top (m), saturated at max_concentration
        self.loose = (np.zeros(thickness.size) if loose is None
                      else np.minimum(_finite(loose), thickness))
        self.loose_soil = max_concentration * self.loose * cell_area
        self.loose_water = (1.0 - max_concentration) * self.loose * cell_area
        in_situ = thickness - self.loose
        self.soil = max_concentration * in_situ * cell_area + self.loose_soil
        self.water = self.pore_water(in_situ) * cell_area + self.loose_water
        self.last_thickness = thickness.copy()

    def pore_water(self, thickness):
        """Free water (m3 per m2 of bed) of in-situ soil ``thickness`` (m) thick."""
        return self.saturation * (1.0 - self.max_concentration) * thickness

    def soil_volume(self):
        """Soil in the bed (m3)."""
        return float(self.soil.sum())

    def water_volume(self):
        """Free water in the bed (m3)."""
        return float(self.water.sum())

    def loose_thickness(self):
        """Thickness of loose deposit at the top of each column (m), read-only."""
        view = self.loose.view()
        view.flags.writeable = False
        return view

    def take(self, nodes, depth, thickness, elevation):
        """Remove ``depth`` (m) from the top of the columns at ``nodes``.

        Loose deposit goes first, then in-situ soil at its own concentration.
        Returns the soil and free-water volumes removed (m3); what the removed
        volume holds beyond them is pore space without free water.
        """
        soil = np.zeros(nodes.size)
        water = np.zeros(nodes.size)
        _take_top(nodes, depth, thickness, elevation, self.soil, self.water, self.loose,
                  self.loose_soil, self.loose_water, self.cell_area, soil, water)
        return soil, water

    def absorb_external_change(self, thickness):
        """Account for changes another component made to the bed since our last write.

        Gains are in-situ soil at ``max_concentration`` with its pore water
        (regolith); losses are taken from the top of the column. Returns the
        soil and water volumes added (negative for a loss).
        """
        change = _finite(thickness) - _finite(self.last_thickness)
        changed = np.flatnonzero(change)
        if changed.size == 0:
            return 0.0, 0.0
        d = change[changed]
        soil_before = self.soil_volume()
        water_before = self.water_volume()
        gain = changed[d > 0.0]
        self.soil[gain] += self.max_concentration * d[d > 0.0] * self.cell_area
        self.water[gain] += self.pore_water(d[d > 0.0]) * self.cell_area
        loss = changed[d < 0.0]
        if loss.size:
            # undo the change, then take it off the top as the flow would
            restored = self.last_thickness.copy()
            restored[gain] = thickness[gain]
            elevation = np.zeros_like(restored)
            self.take(loss, -d[d < 0.0], restored, elevation)
        return self.soil_volume() - soil_before, self.water_volume() - water_before

    def remember(self, thickness):
        """Store the thickness we wrote, to detect outside changes next time."""
        self.last_thickness[:] = thickness

    # -- saved state (landlab_debris.component.state) -----------------------------------
    #: The node arrays that make up the bed's state.
    STATE_ARRAYS = ("soil", "water", "loose", "loose_soil", "loose_water", "last_thickness")

    def save_state(self):
        """The bed's state: a dict of copies of its node arrays (:attr:`STATE_ARRAYS`)."""
        return {name: getattr(self, name).copy() for name in self.STATE_ARRAYS}

    def restore_state(self, state):
        """Set the bed from a dict of :meth:`save_state`.

        Every array is checked (present, one finite value per node) before
        any is written: on ``ValueError`` the bed is unchanged.
        """
        from .checks import require_state

        shape = self.soil.shape
        checked = require_state(state, "bed", {name: shape for name in self.STATE_ARRAYS})
        for name, values in checked.items():
            getattr(self, name)[:] = values


def _finite(thickness):
    """``thickness`` with its non-finite values (NODATA at closed nodes) as zero."""
    if np.all(np.isfinite(thickness)):
        return thickness
    return np.where(np.isfinite(thickness), thickness, 0.0)


@njit(cache=True)
def _take_top(nodes, depth, thickness, elevation, soil, water, loose, loose_soil, loose_water,
              cell_area, soil_out, water_out):
    """Remove ``depth`` from the top of each column; write what it held."""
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


@njit(cache=True)
def uptake(deficit, excess, rate, dt):
    """Soil (m3) a particle takes up in ``dt`` towards its carrying limit.

    ``deficit`` is ``c_lim V - s`` (m3), ``excess`` is ``c_lim (1 + p) - 1``
    for material bringing ``p`` m3 of water per m3 of soil (negative when it
    is denser than ``c_lim``), ``rate`` is ``D/h**2`` (1/s). Exact solution of
    ``ds/dt = rate * (c_lim V - s)`` while ``V`` grows by ``(1 + p) ds``:
    the deficit decays as ``exp(-rate (-excess) t)``, so the uptake tends to
    the carrying capacity ``deficit / -excess`` and never passes it.

    Examples
    --------
    >>> round(uptake(0.6, -0.4, 1e9, 1.0), 12)   # a thin film: all it can carry
    1.5
    >>> round(uptake(0.6, 0.0, 0.01, 1.0), 12)   # no limit: linear in time
    0.006
    """
    a = -excess * rate * dt
    if abs(a) < 1e-9:
        return deficit * rate * dt
    return deficit * -math.expm1(-a) / -excess


@njit(cache=True)
def erode(data, state, n, dt, diffusion, layer_thickness, thickness, elevation, bed_soil,
          bed_water, loose, loose_soil, loose_water, erosion, cell_area, icr_loose_at_node,
          icr_bed_at_node, c_max, relation, delta, node_code, x0, y0, dx, nrows, ncols,
          grav_accel, rest_froude):
    """Moving particles take up soil from the bed beneath them (module docstring).

    Only a flow takes up its bed: a particle slower than ``rest_froude``
    times ``sqrt(g h)`` (still water in a hollow, or the water a deposit has
    just shed) does not, so that the same water cannot take up a deposit,
    lay it down at rest and take it up again without end.

    The slope that sets the carrying limit is the steepest descent from the
    particle's node: a hollow's floor cannot be carried out of it, so erosion
    cuts back scarps instead of digging pits. The layer exposed at the top of
    the column (loose deposit, then in-situ soil) is eroded, one at a time.

    Serial on purpose: several particles share one column.

    Returns
    -------
    entrained_soil, entrained_water : float
        Volumes (m3) taken from the bed.
    """
    ent_soil = 0.0
    ent_water = 0.0
    for i in range(n):
        if state[i] != MOVING:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR or thickness[node] <= 0.0:
            continue
        h = data[DEPTH, i]
        volume = data[VOLUME, i]
        soil = data[SOIL, i]
        if h * h <= 0.0:
            continue  # no depth, or a film so thin that its rate D / h**2 overflows
        if data[VX, i] ** 2 + data[VY, i] ** 2 < rest_speed_squared(h, grav_accel, rest_froude):
            continue  # still water: only a flow takes up its bed
        slope = downhill_slope(node, elevation, node_code, dx, nrows, ncols)
        on_loose = loose[node] > 0.0
        if on_loose:
            strength = icr_loose_at_node[node]
            layer_soil = loose_soil[node]
            layer_water = loose_water[node]
            layer_volume = loose[node] * cell_area
        else:
            strength = icr_bed_at_node[node]
            layer_soil = bed_soil[node] - loose_soil[node]
            layer_water = bed_water[node] - loose_water[node]
            layer_volume = (thickness[node] - loose[node]) * cell_area
        if layer_soil <= 0.0:
            continue
        c_lim = concentration_of(slope, icr_loose_at_node[node], c_max, relation, delta)
        # The layer gives way only if the flow, mixed with the top layer of
        # the bed, would dilute it below the concentration that holds it on
        # the slope: a film much thinner than that layer cannot.
        c_layer = layer_soil / layer_volume
        c_hold = concentration_of(slope, strength, c_max, relation, delta)
        c_lim = min(c_lim, (c_hold * (h + layer_thickness) - c_layer * layer_thickness) / h)
        deficit = c_lim * volume - soil
        if deficit <= 1e-12 * soil:
            continue  # (a particle at c_lim to round-off, e.g. deposit taken back)
        water_per_soil = layer_water / layer_soil
        taken = uptake(deficit, c_lim * (1.0 + water_per_soil) - 1.0, diffusion / (h * h), dt)
        taken = min(taken, layer_soil)
        if taken <= 0.0:
            continue
        taken, water = take_from_column(node, taken, layer_soil, layer_water, layer_volume,
                                        cell_area, on_loose, thickness, elevation, erosion,
                                        bed_soil, bed_water, loose, loose_soil, loose_water)
        # the picked-up material was at rest: momentum is shared
        grown = volume + taken + water
        data[VX, i] *= volume / grown
        data[VY, i] *= volume / grown
        data[VOLUME, i] = grown
        data[SOIL, i] = soil + taken
        ent_soil += taken
        ent_water += water
    return ent_soil, ent_water


@njit(cache=True)
def settle_and_remove(
    data,
    state,
    n,
    settle_time,
    thickness,
    elevation,
    bed_soil,
    bed_water,
    loose,
    loose_soil,
    loose_water,
    deposit,
    max_depth,
    max_speed,
    node_code,
    spread_length,
    max_flux,
    arrival,
    arrival_depth,
    time,
    x0,
    y0,
    dx,
    nrows,
    ncols,
    c_max,
):
    """Raise the node maxima, then remove the particles that left or came to rest.

    One ordered pass. The maxima of depth, speed and momentum flux
    (depth * speed**2) at each node take those of the particles in its cell,
    and a node whose ``arrival`` is still NaN takes ``time`` (the end of this
    sub-step, in event time) once a particle in its cell is at least
    ``arrival_depth`` deep.

    A particle that crossed an outlet is tallied as outflow. A particle held at
    rest for ``settle_time`` seconds joins the bed as loose deposit, spread
    over the interior nodes under its kernel (Wendland weights of smoothing
    length ``spread_length``, normalised to one), so that deposits are smooth
    and exactly conservative. The bed takes its soil with the water that the
    pores hold at ``c_max`` (a deposit is saturated soil, not a puddle): a
    particle wetter than that leaves the rest of its water as a water
    particle where it was, moving again, which runs on or ponds (water has no
    yield, so it never joins the bed this way). ``c_max`` 0 lays every
    particle whole (the end of a run). The remaining particles are compacted
    to the front, keeping their order.

    Returns
    -------
    n_kept : int
    out_soil, out_water, deposited_soil, deposited_water : float
        Volumes (m3) that left through outlets and that joined the bed.
    """
    keep = 0
    out_soil = 0.0
    out_water = 0.0
    dep_soil = 0.0
    dep_water = 0.0
    nq = data.shape[0]
    cell_area = dx * dx
    reach = int(math.ceil(2.0 * spread_length / dx))
    for i in range(n):
        px = data[X, i]
        py = data[Y, i]
        node = node_of(px, py, x0, y0, dx, nrows, ncols)
        if node >= 0:
            speed = np.sqrt(data[VX, i] ** 2 + data[VY, i] ** 2)
            max_depth[node] = max(max_depth[node], data[DEPTH, i])
            max_speed[node] = max(max_speed[node], speed)
            max_flux[node] = max(max_flux[node], data[DEPTH, i] * speed * speed)
            if np.isnan(arrival[node]) and data[DEPTH, i] >= arrival_depth:
                arrival[node] = time
        st = state[i]
        if st == LEFT:
            out_soil += data[SOIL, i]
            out_water += data[VOLUME, i] - data[SOIL, i]
            continue
        if st == HALTED and data[REST_TIME, i] >= settle_time:
            volume = data[VOLUME, i]
            soil = data[SOIL, i]
            # The bed takes the soil with the water its pores hold at c_max; a
            # particle wetter than that leaves the rest as water, which runs on.
            excess = volume - soil / c_max if c_max > 0.0 else 0.0
            sheds = excess > 1e-9 * volume
            if sheds:
                volume = soil / c_max
                data[VOLUME, i] = excess
                data[SOIL, i] = 0.0
                data[REST_TIME, i] = 0.0
            row = node // ncols
            col = node % ncols
            total = 0.0
            for r in range(max(row - reach, 0), min(row + reach + 1, nrows)):
                for c in range(max(col - reach, 0), min(col + reach + 1, ncols)):
                    k = r * ncols + c
                    if node_code[k] == INTERIOR:
                        total += wendland(math.hypot(x0 + c * dx - px, y0 + r * dx - py),
                                          spread_length)
            for r in range(max(row - reach, 0), min(row + reach + 1, nrows)):
                for c in range(max(col - reach, 0), min(col + reach + 1, ncols)):
                    k = r * ncols + c
                    if total > 0.0:
                        if node_code[k] != INTERIOR:
                            continue
                        w = wendland(math.hypot(x0 + c * dx - px, y0 + r * dx - py),
                                     spread_length) / total
                        if w <= 0.0:
                            continue
                    elif k == node:
                        w = 1.0
                    else:
                        continue
                    rise = w * volume / cell_area
                    thickness[k] += rise
                    elevation[k] += rise
                    deposit[k] += rise
                    loose[k] += rise
                    loose_soil[k] += w * soil
                    loose_water[k] += w * (volume - soil)
                    bed_soil[k] += w * soil
                    bed_water[k] += w * (volume - soil)
            dep_soil += soil
            dep_water += volume - soil
            if sheds:
                if keep != i:
                    for q in range(nq):
                        data[q, keep] = data[q, i]
                state[keep] = MOVING
                keep += 1
            continue
        if keep != i:
            for q in range(nq):
                data[q, keep] = data[q, i]
            state[keep] = st
        keep += 1
    return keep, out_soil, out_water, dep_soil, dep_water


@njit(cache=True)
def restart_stirred_clocks(data, state, n, x0, y0, dx, nrows, ncols, reach, grav_accel,
                           rest_froude, moving_fraction, debris):
    """Restart the rest clock of every soil particle whose flow is not yet still.

    The particles of debris (soil concentration at least ``debris``; the
    component passes half of ``max_concentration``), linked where their
    nodes are at most
    ``reach`` nodes apart (in rows and in columns: within the pair forces'
    reach), make up separate bodies of flow. A body of which more than
    ``moving_fraction`` of the volume moves faster than its rest speed
    (``rest_froude sqrt(g h)``, each particle at its own depth) is stirred:
    the clock (``REST_TIME``) of each of its particles is set back to zero,
    so that none of them joins the bed while that much of the body moves.
    A front that pauses while the flow behind it still pushes stays in the
    flow, part of its pressure field, held by its own yield until the whole
    body has stopped (docs/model.md Section 9). Muddier water links nothing
    and stirs nothing (it runs past a deposit without pushing it): each of
    its particles joins the bed once it has itself been at rest for the
    settle time, and water without soil never rests.

    The bodies are labelled by a flood fill over the nodes of the particles'
    bounding box, so the cost is that of the flow's extent, not the grid's.

    Returns
    -------
    int
        The number of bodies of flow (0 without soil particles).
    """
    r0 = nrows
    r1 = -1
    c0 = ncols
    c1 = -1
    home = np.full(n, -1, dtype=np.int64)  # each debris particle's node; -1 for the rest
    for i in range(n):
        if data[SOIL, i] < debris * data[VOLUME, i] or state[i] == LEFT:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0:
            continue
        home[i] = node
        r = node // ncols
        c = node % ncols
        r0 = min(r0, r)
        r1 = max(r1, r)
        c0 = min(c0, c)
        c1 = max(c1, c)
    if r1 < 0:
        return 0
    h = r1 - r0 + 1
    w = c1 - c0 + 1
    label = np.full(h * w, -2, dtype=np.int64)  # -2: no soil particle; -1: not yet labelled
    for i in range(n):
        node = home[i]
        if node >= 0:
            label[(node // ncols - r0) * w + node % ncols - c0] = -1
    stack = np.empty(h * w, dtype=np.int64)
    bodies = 0
    for seed in range(h * w):
        if label[seed] != -1:
            continue
        label[seed] = bodies
        top = 0
        stack[top] = seed
        top += 1
        while top > 0:
            top -= 1
            k = stack[top]
            r = k // w
            c = k % w
            for rr in range(max(r - reach, 0), min(r + reach + 1, h)):
                for cc in range(max(c - reach, 0), min(c + reach + 1, w)):
                    q = rr * w + cc
                    if label[q] == -1:
                        label[q] = bodies
                        stack[top] = q
                        top += 1
        bodies += 1
    # Per body: its volume, and the volume of its particles that move
    # faster than their rest speed. A body moves while a tenth of it does
    # (``moving_fraction``): not its centre of mass, which stands still in a
    # pile spreading evenly all round, and not any one particle, since a few
    # rattle against near-coincident neighbours (at a metre a second, for
    # minutes) inside a body that has stopped.
    sums = np.zeros((2, bodies))
    body = np.full(n, -1, dtype=np.int64)  # each debris particle's body
    for i in range(n):
        node = home[i]
        if node < 0:
            continue
        b = label[(node // ncols - r0) * w + node % ncols - c0]
        body[i] = b
        v = data[VOLUME, i]
        sums[0, b] += v
        if data[VX, i] ** 2 + data[VY, i] ** 2 > rest_speed_squared(data[DEPTH, i], grav_accel,
                                                                    rest_froude):
            sums[1, b] += v
    for i in range(n):
        b = body[i]
        if b >= 0 and sums[1, b] > moving_fraction * sums[0, b]:
            data[REST_TIME, i] = 0.0
    return bodies


@njit(cache=True)
def deposit_met_by_flow(data, state, n, deposit, loose, elevation, node_code, icr_loose_at_node,
                        c_max, relation, delta, dx, x0, y0, nrows, ncols, grav_accel,
                        rest_froude, met):
    """Mark the nodes whose deposit of this event a dense moving flow runs into.

    A moving particle (faster than its rest speed, with a velocity head
    ``|v|**2 / 2g`` at least the deposit's thickness) at least as concentrated
    as the most the erosion law lets it carry on its node's slope
    (:func:`erode`'s equilibrium concentration: such a flow cannot take the
    deposit up by mixing) meets the deposit as a body, not as a bed to
    scour: the deposit laid in this event that is still loose at its node
    (``min(deposit, loose)``) is marked in ``met`` (1), to be taken back into
    the flow as particles (:func:`take_back_deposit`), where the pressure
    field and the yield decide again whether it moves. Returns the number of
    nodes marked.
    """
    marked = 0
    for i in range(n):
        if state[i] != MOVING or data[SOIL, i] <= 0.0:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0 or node_code[node] != INTERIOR or met[node]:
            continue
        if min(deposit[node], loose[node]) <= 0.0:
            continue
        # it must be able to run up the deposit it meets: a velocity head
        # |v|**2 / 2g of at least its thickness (a flow creeping at the edge
        # of a resting body does not push the body's deposit)
        speed2 = data[VX, i] ** 2 + data[VY, i] ** 2
        if speed2 < 2.0 * grav_accel * min(deposit[node], loose[node]):
            continue
        if speed2 <= rest_speed_squared(data[DEPTH, i], grav_accel, rest_froude):
            continue
        slope = downhill_slope(node, elevation, node_code, dx, nrows, ncols)
        c_eq = concentration_of(slope, icr_loose_at_node[node], c_max, relation, delta)
        if data[SOIL, i] < c_eq * data[VOLUME, i]:
            continue  # a flow that can still load itself erodes the deposit instead
        met[node] = 1
        marked += 1
    return marked


def take_back_deposit(nodes, thickness, elevation, bed_soil, bed_water, loose, loose_soil,
                      loose_water, deposit, x0, y0, dx, ncols, particle_volume,
                      smallest=0.1, shift=0):
    """Take this event's loose deposit at ``nodes`` off the bed, as particles at rest.

    Each node gives ``min(deposit, loose)`` (m) of loose deposit (its soil and
    water in proportion), as ``max(1, round(volume / particle_volume))``
    particles on a regular sub-lattice of its cell, shifted within a
    sub-cell by a point of a golden-ratio sequence that ``shift`` (the
    component passes the event time in ms) picks, so that particles taken
    back at one node at different times do not coincide (coincident
    particles exert no pressure on each other); a node whose share is
    below ``smallest`` of a particle's volume keeps it. Returns the
    particles' x, y, volume, soil and depth (arrays), and the soil and water
    (m3) taken.
    """
    cell_area = dx * dx
    t = np.minimum(deposit[nodes], loose[nodes])
    keep = t * cell_area >= smallest * particle_volume
    nodes = nodes[keep]
    t = t[keep]
    if nodes.size == 0:
        empty = np.zeros(0)
        return empty, empty, empty, empty, empty, 0.0, 0.0
    fraction = t / loose[nodes]
    soil = fraction * loose_soil[nodes]
    water = fraction * loose_water[nodes]
    whole = fraction >= 1.0 - 1e-12
    loose_soil[nodes] = np.where(whole, 0.0, loose_soil[nodes] - soil)
    loose_water[nodes] = np.where(whole, 0.0, loose_water[nodes] - water)
    loose[nodes] = np.where(whole, 0.0, loose[nodes] - t)
    bed_soil[nodes] = np.maximum(bed_soil[nodes] - soil, 0.0)
    bed_water[nodes] = np.maximum(bed_water[nodes] - water, 0.0)
    thickness[nodes] = np.maximum(thickness[nodes] - t, 0.0)
    elevation[nodes] -= t
    deposit[nodes] -= t
    counts = np.maximum(1, np.rint(t * cell_area / particle_volume)).astype(np.int64)
    xs, ys, vs, ss, hs = [], [], [], [], []
    golden = 0.5 * (math.sqrt(5.0) - 1.0)
    for j, (node, k, depth, s, w) in enumerate(zip(nodes, counts, t, soil, water)):
        m = int(math.ceil(math.sqrt(k)))
        u = ((shift + j + 1) * golden) % 1.0 - 0.5
        v = ((shift + j + 1) * golden * golden) % 1.0 - 0.5
        a = (np.arange(k) % m + 0.5 + 0.8 * u) / m - 0.5
        b = (np.arange(k) // m + 0.5 + 0.8 * v) / m - 0.5
        xs.append(x0 + (node % ncols + a) * dx)
        ys.append(y0 + (node // ncols + b) * dx)
        vs.append(np.full(k, (s + w) / k))
        ss.append(np.full(k, s / k))
        hs.append(np.full(k, depth))
    return (np.concatenate(xs), np.concatenate(ys), np.concatenate(vs), np.concatenate(ss),
            np.concatenate(hs), float(soil.sum()), float(water.sum()))
