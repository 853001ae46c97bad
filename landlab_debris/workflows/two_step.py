r"""The two-step method end to end: loose deposit, then rain (docs/model.md Section 8).

:func:`two_step_event` runs the paper's workflow on a catchment: step 1
(:func:`~landlab_debris.workflows.loose_deposit.settle_loose_deposit`) lets the soil of
the steep slopes run down without water and settle as the valley's loose
deposit; step 2 rains on the catchment at a constant intensity, with mixing
on, so that the runoff takes up that deposit and grows into a debris flow
that leaves the valley and spreads on the fan. It records, every
``interval`` seconds, the soil that has passed the valley mouth, and at the
end gives the figures that docs/model.md Section 11 reports for the paper's
field case (Zhouqu): soil delivered, growth, front speed at the mouth,
runout beyond it, deposit volume and area. :func:`format_two_step` prints
them beside the Zhouqu figures.

The *valley mouth* is given as the region past it (``fan``: a node mask, or
the :data:`~landlab_debris.workflows.synthetic.FAN` zone of a grid made by
:func:`~landlab_debris.workflows.synthetic.catchment`). The soil *delivered past the
mouth* at a time is the soil (solids, m3) of the particles in that region,
plus the soil that left the grid through its open boundaries (all of which
lie past the mouth on a catchment), plus the net gain of soil of the bed in
that region since step 2 began. It is a net figure: soil eroded past the
mouth and laid down again above it (a deposit spreads over the nodes under a
particle's kernel) counts against it. Rain is clear water, so the soil
delivered was taken up from the bed.
"""

import math
import time

import numpy as np

from ..component.debris_flow_particles import DebrisFlowParticles
from .loose_deposit import settle_loose_deposit
from ..io.summary import RUNOUT_DEPTH
from .synthetic import CHANNEL, FAN, ZONE, ZONES

__all__ = ["two_step_event", "format_two_step", "ZHOUQU", "valley_mouth"]

#: Figures of the paper's field case, docs/model.md Section 11 (Sanyanyu gully
#: unless said): for comparison in kind, not in value.
ZHOUQU = {
    "rain": "96.77 mm in one hour",
    "delivered": "about 1.81 million m3 of solids (two gullies)",
    "front_speed": "up to 27 m/s at the gully mouth (Luojiayu 14.76 m/s)",
    "front_mean_speed": "16 m/s over the 2 km to the town (Luojiayu about 8 m/s)",
    "runout": "about 2 km beyond the mouth",
    "deposit": "fan about 2 km by 200 m, 2-7 m thick (4 m on average)",
    "gradients": "0.27-0.28 upper branches, 0.092 lower reach",
}

#: The component's parameters of the workflow unless given. ``critical_slope``
#: 0.15: a loose deposit weak enough that a flow diluted on the 0.09 lower
#: channel carries it onto the fan. ``erosion_law`` "mixing": the paper's
#: exchange, for which the workflow was built; the shear law (the component's
#: default, docs/model.md Section 6b) does not serve it yet: on the demo's
#: catchment (60 x 40 nodes, 97 mm/hr for an hour) it entrained 34,316 m3 of
#: soil for a net bed loss of 1,064 m3 (32x) and delivered 1,254 m3, against
#: 19,040 m3 for 2,179 (8.7x) and 3,048 m3 with mixing, because rain water
#: takes up again, without end, the weak loose deposit that the flow lays on
#: the 0.09 channel; without ``bed_critical_slope`` 3.0 it also cut 26,290 m3
#: into the in-situ soil (19 Dec 2026). ``bed_critical_slope`` 3.0: in-situ
#: soil held by roots and cohesion. With 1.0, the rain films on slopes of
#: 0.4-0.9 still take up in-situ soil (under the mixing law a flow may erode
#: a bed gentler than its critical slope while it can dilute the top layer,
#: docs/model.md Section 6a) and the hillsides, not the loose deposit, feed
#: the flow; 3.0 leaves them nearly alone, so that the loose deposit of step
#: 1 is the source. ``runoff_model`` "particles": the workflow's figures were
#: measured with it; with the grid's sheet (the component's default) the soil
#: the small catchment of tests/test_two_step.py delivers scatters over three
#: seeds by 42 % (830, 937 and 570 m3, against 5-9 %), and under the shear law
#: without the stand-in by 7 % (719, 726, 678 m3; 20 Dec 2026).
DEFAULTS = {"critical_slope": 0.15, "bed_critical_slope": 3.0, "manning_n": 0.1,
            "erosion_law": "mixing", "runoff_model": "particles"}


def _node_mask(grid, mask, name):
    if isinstance(mask, str):
        mask = grid.at_node[mask]
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != (grid.number_of_nodes,):
        raise ValueError(f"{name}: expected one value per node ({grid.number_of_nodes}), "
                         f"got shape {mask.shape}")
    return mask


def valley_mouth(grid, fan):
    """The nodes just above the valley mouth, and the one the channel passes through.

    Parameters
    ----------
    grid : RasterModelGrid
    fan : ndarray of bool
        The region past the mouth.

    Returns
    -------
    mouth : ndarray of int
        Open nodes outside ``fan`` with a neighbour (D4) in it.
    apex : int
        Where the channel leaves the valley: the lowest of them on the
        :data:`~landlab_debris.workflows.synthetic.CHANNEL` zone when the grid has the
        field ``catchment__zone``, else the lowest of them.

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import CHANNEL, FAN, ZONE, catchment
    >>> grid = catchment((40, 30), 10.0)
    >>> mouth, apex = valley_mouth(grid, grid.at_node[ZONE] == FAN)
    >>> bool(grid.at_node[ZONE][apex] == CHANNEL), bool(apex in mouth)
    (True, True)
    """
    fan = np.asarray(fan, dtype=bool)
    neighbours = grid.adjacent_nodes_at_node
    touches = np.any(np.where(neighbours >= 0, fan[neighbours], False), axis=1)
    open_nodes = np.asarray(grid.status_at_node) != 4
    mouth = np.flatnonzero(touches & ~fan & open_nodes)
    if mouth.size == 0:
        raise ValueError("fan: no open node outside it borders it: no valley mouth")
    candidates = mouth
    if ZONE in grid.at_node:
        on_channel = mouth[grid.at_node[ZONE][mouth] == CHANNEL]
        candidates = on_channel if on_channel.size else mouth
    apex = int(candidates[np.argmin(grid.at_node["topographic__elevation"][candidates])])
    return mouth, apex


def _bed_soil(flow):
    # soil volume (m3) of each bed column; the component keeps it per node
    return flow.bed_soil


def _soil_past(flow, fan, bed_soil_start):
    grid = flow.grid
    p = flow.particles
    x0, y0, dx = grid.x_of_node[0], grid.y_of_node[0], grid.dx
    col = np.clip(np.rint((p["x"] - x0) / dx).astype(np.int64), 0, grid.shape[1] - 1)
    row = np.clip(np.rint((p["y"] - y0) / dx).astype(np.int64), 0, grid.shape[0] - 1)
    inside = fan[row * grid.shape[1] + col]
    moving = float(np.sum((p["volume"] * p["c"])[inside]))
    bed = float(np.sum((_bed_soil(flow) - bed_soil_start)[fan]))
    return moving + flow.budget.soil.outflow + bed


def _mouth_concentration(grid, mouth):
    # soil concentration of the flow across the mouth, weighted by its depth
    depth = grid.at_node["debris_flow__flow_depth"][mouth]
    total = float(depth.sum())
    if total <= 0.0:
        return 0.0
    return float(np.sum(depth * grid.at_node["debris_flow__soil_concentration"][mouth]) / total)


def two_step_event(grid, rain_mm_per_hr=97.0, duration=3600.0, *, fan=None,
                   steeper_than=0.75, sources=None, interval=30.0, settle_max_time=600.0,
                   settle_dt=5.0, deposit_threshold=0.1, progress=None, **params):
    """Build the valley's loose deposit, then rain on it: the paper's two-step run.

    Parameters
    ----------
    grid : RasterModelGrid
        With ``topographic__elevation`` and ``soil__depth``; changed in place.
    rain_mm_per_hr : float or array_like, optional
        Rainfall intensity of step 2 (mm/hr), scalar or per node; the default
        is Zhouqu's hour (docs/model.md Section 11).
    duration : float, optional
        Length of step 2 (s): the rain lasts as long.
    fan : array_like of bool or str, optional
        The region past the valley mouth (node mask or field name); defaults
        to the :data:`~landlab_debris.workflows.synthetic.FAN` zone of the field
        ``catchment__zone``.
    steeper_than, sources : optional
        Step 1's sources: all the soil of core nodes steeper than
        ``steeper_than`` (default), or ``sources`` (depths per node, or a
        field name), which wins when given. See
        :func:`~landlab_debris.workflows.loose_deposit.settle_loose_deposit`.
    interval : float, optional
        Time (s) between the records of step 2 (and between calls of
        ``run_one_step``).
    settle_max_time, settle_dt : float, optional
        Step 1's ``max_time`` and ``dt`` (s).
    deposit_threshold : float, optional
        Thickness (m) of net bed rise from which a node counts in the deposit
        area.
    progress : callable, optional
        Called as ``progress(time, flow)`` after every interval of step 2.
    **params
        Parameters of :class:`~landlab_debris.DebrisFlowParticles` for both
        steps (step 1 runs without mixing: it ignores
        ``diffusion_coefficient``); :data:`DEFAULTS` unless given.

    Returns
    -------
    dict
        ``step1`` (the dictionary of ``settle_loose_deposit``, its component
        removed) and ``released_soil`` (m3 of solids set moving in step 1);
        the records of step 2, arrays of one value per interval: ``times``
        (s), ``soil_past_mouth`` (m3 of solids), ``moving_volume`` (m3),
        ``particles``, ``mouth_concentration`` (the soil concentration of
        the flow across the mouth, weighted by its depth); ``step1_bed_change``
        (m per node: the change of ``soil__depth`` made by step 1), ``fan``,
        ``mouth`` and ``apex`` (see :func:`valley_mouth`); and the figures
        ``delivered_soil`` (m3 of solids past the mouth at the end), ``soil_moving_at_start`` (m3 of solids moving
        when the rain began), ``growth_factor`` (delivered / released in step
        1), ``growth_over_start`` (delivered / moving at the start; inf when
        nothing moved), ``entrained_soil``, ``peak_mouth_speed`` (m/s, the
        largest speed at the mouth), ``front_mean_speed`` (m/s: the distance
        from the apex to the furthest node reached past the mouth over the
        time from the arrival at the apex (or, if the flow was never
        ``arrival_depth`` deep there, the first arrival at the mouth) to the
        arrival there; NaN when the flow arrived there first),
        ``runout_beyond_mouth`` (m), ``deposit_volume`` and ``deposit_area``
        (m3 and m2 of net bed rise of at least ``deposit_threshold``, over the
        whole grid) with ``deposit_volume_by_zone`` when the grid has zones,
        ``nodes``, ``peak_particles``, ``wall_time`` (s, both steps),
        ``wall_per_minute`` (s of wall time per simulated minute of step 2),
        ``relative_error`` (of step 2's budget) and ``component`` (step 2's).

    Examples
    --------
    >>> from landlab_debris.workflows.synthetic import catchment
    >>> grid = catchment((24, 16), 10.0, branches=2)
    >>> result = two_step_event(grid, 97.0, 60.0, interval=30.0, settle_max_time=60.0)
    >>> result["times"].tolist()
    [0.0, 30.0, 60.0]
    >>> bool(result["relative_error"] < 1e-9)
    True
    """
    start = time.perf_counter()
    fan = _checked_fan(grid, fan, duration, interval)
    params = {**DEFAULTS, **params}
    mouth, apex = valley_mouth(grid, fan)
    soil_before = grid.at_node["soil__depth"].copy()
    step1, released_soil = _settle(grid, params, sources, steeper_than, settle_max_time,
                                   settle_dt)
    # step 2: rain with mixing on
    flow = DebrisFlowParticles(grid, rainfall_intensity=rain_mm_per_hr, **params)
    flow.start_event()
    loose = grid.at_node["soil__depth"] - soil_before
    records = _rain(flow, fan, mouth, duration, interval, progress)
    runout, mean_speed = _front(grid, fan, mouth, apex)
    deposit = _deposit(grid, deposit_threshold)
    delivered = records["delivered"]
    moving_at_start = records["soil_moving_at_start"]
    budget = flow.budget
    return {
        "step1": step1,
        "released_soil": released_soil,
        **{key: records[key] for key in ("times", "soil_past_mouth", "moving_volume",
                                          "particles", "mouth_concentration")},
        "step1_bed_change": loose,
        "fan": fan,
        "mouth": mouth,
        "apex": apex,
        "delivered_soil": delivered,
        "soil_moving_at_start": moving_at_start,
        "growth_factor": delivered / released_soil if released_soil > 0.0 else float("nan"),
        "growth_over_start": (delivered / moving_at_start if moving_at_start > 0.0
                              else float("inf") if delivered > 0.0 else float("nan")),
        "entrained_soil": float(budget.soil.entrained),
        "rain_water": float(budget.water.added),
        "peak_mouth_speed": float(grid.at_node["debris_flow__max_speed"][mouth].max()),
        "front_mean_speed": mean_speed,
        "runout_beyond_mouth": runout,
        **deposit,
        "deposit_threshold": float(deposit_threshold),
        "nodes": int(grid.number_of_nodes),
        "peak_particles": int(max(records["peak"], max(records["particles"]))),
        "duration": float(duration),
        "wall_time": time.perf_counter() - start,
        "wall_per_minute": records["wall"] / (duration / 60.0),
        "relative_error": float(budget.relative_error),
        "component": flow,
    }


def _checked_fan(grid, fan, duration, interval):
    """The region past the mouth as a node mask; the times checked."""
    if fan is None:
        if ZONE not in grid.at_node:
            raise ValueError(f"fan: not given, and the grid has no {ZONE} field")
        fan = grid.at_node[ZONE] == FAN
    fan = _node_mask(grid, fan, "fan")
    if not (math.isfinite(duration) and duration > 0.0):
        raise ValueError(f"duration: must be > 0, got {duration}")
    if not (math.isfinite(interval) and interval > 0.0):
        raise ValueError(f"interval: must be > 0, got {interval}")
    return fan


def _settle(grid, params, sources, steeper_than, max_time, dt):
    """Step 1, the loose deposit (no water, so no mixing): its figures and the soil released."""
    dry = {key: value for key, value in params.items() if key != "diffusion_coefficient"}
    if sources is not None:
        step1 = settle_loose_deposit(grid, sources=sources, max_time=max_time, dt=dt, **dry)
    else:
        step1 = settle_loose_deposit(grid, steeper_than=steeper_than, max_time=max_time,
                                     dt=dt, **dry)
    released_soil = float(step1["component"].budget.soil.released)
    return {key: value for key, value in step1.items() if key != "component"}, released_soil


def _rain(flow, fan, mouth, duration, interval, progress):
    """Step 2's run, recorded every ``interval``: the arrays of :func:`two_step_event`.

    Also ``delivered`` (the last soil past the mouth, m3), ``soil_moving_at_start``,
    ``peak`` (the most particles seen) and ``wall`` (s of wall time of the run).
    """
    grid = flow.grid
    bed_soil_start = _bed_soil(flow).copy()
    moving_at_start = float(flow.budget.soil.moving)
    times, past, moving, particles = [0.0], [0.0], [flow.moving_volume], [0]
    concentration = [0.0]
    peak = 0
    rain_start = time.perf_counter()
    steps = max(1, math.ceil(duration / interval - 1e-9))
    done = 0.0
    for k in range(1, steps + 1):
        target = duration if k == steps else k * interval
        flow.run_one_step(target - done)
        done = target
        times.append(done)
        past.append(_soil_past(flow, fan, bed_soil_start))
        moving.append(flow.moving_volume)
        particles.append(flow.number_of_particles)
        concentration.append(_mouth_concentration(grid, mouth))
        peak = max(peak, flow.number_of_particles)
        if progress is not None:
            progress(done, flow)
    return {"times": np.array(times), "soil_past_mouth": np.array(past),
            "moving_volume": np.array(moving), "particles": np.array(particles),
            "mouth_concentration": np.array(concentration),
            "delivered": past[-1], "soil_moving_at_start": moving_at_start, "peak": peak,
            "wall": time.perf_counter() - rain_start}


def _front(grid, fan, mouth, apex):
    """The runout beyond the mouth (m) and the front's mean speed (m/s; NaN if unknown).

    The runout is the distance from the apex to the furthest node reached
    past the mouth; the speed, the runout over the time from the arrival at
    the apex (else the first arrival at the mouth) to the arrival there.
    """
    f = grid.at_node
    reached = f["debris_flow__max_flow_depth"] >= RUNOUT_DEPTH
    far = np.flatnonzero(reached & fan)
    runout = 0.0
    mean_speed = float("nan")
    if far.size:
        distance = np.hypot(grid.x_of_node[far] - grid.x_of_node[apex],
                            grid.y_of_node[far] - grid.y_of_node[apex])
        runout = float(distance.max())
        furthest = far[np.argmax(distance)]
        arrival = f["debris_flow__arrival_time"]
        first = arrival[apex]
        if not np.isfinite(first):
            reached_mouth = arrival[mouth][np.isfinite(arrival[mouth])]
            first = reached_mouth.min() if reached_mouth.size else float("nan")
        lag = arrival[furthest] - first
        if np.isfinite(lag) and lag > 0.0:
            mean_speed = runout / float(lag)
    return runout, mean_speed


def _deposit(grid, threshold):
    """Volume and area of net bed rise of at least ``threshold`` m, and the volume by zone."""
    f = grid.at_node
    area = grid.dx * grid.dy
    rise = f["debris_flow__net_bed_change"]
    counted = rise >= threshold
    deposit_by_zone = None
    if ZONE in f:
        deposit_by_zone = {name: float(np.sum(rise[counted & (f[ZONE] == code)]) * area)
                           for code, name in ZONES.items()}
    return {"deposit_volume": float(np.sum(rise[counted]) * area),
            "deposit_area": float(np.count_nonzero(counted) * area),
            "deposit_volume_by_zone": deposit_by_zone}


def format_two_step(result):
    """The figures of :func:`two_step_event` as text, beside Zhouqu's (Section 11).

    Parameters
    ----------
    result : dict
        What :func:`two_step_event` returned.

    Returns
    -------
    str
        Aligned lines: ours, then the paper's field case in kind.
    """
    r = result
    s1 = r["step1"]
    lines = [
        f"  step 1: released {s1['released_volume']:,.0f} m3 "
        f"({r['released_soil']:,.0f} m3 of soil), settled in {s1['time']:.0f} s"
        f"{'' if s1['at_rest'] else ' (time limit: the rest laid down where it was)'}",
        f"  step 2: {r['duration'] / 60.0:.0f} min of rain, {r['rain_water']:,.0f} m3 of "
        f"water; {r['entrained_soil']:,.0f} m3 of soil entrained",
    ]
    growth_start = r["growth_over_start"]
    start_text = ("nothing moved when the rain began" if not math.isfinite(growth_start)
                  else f"{growth_start:.2f}")
    by_zone = r.get("deposit_volume_by_zone")
    zones = ""
    if by_zone:
        zones = " (" + ", ".join(f"{name} {volume:,.0f}" for name, volume in by_zone.items()
                                 if volume > 0.0) + ")"
    growth = (f"{r['growth_factor']:.2f}" if math.isfinite(r["growth_factor"])
              else "n/a (step 1 released no soil)")
    speed = (f"{r['front_mean_speed']:.1f} m/s" if math.isfinite(r["front_mean_speed"])
             else "n/a (the front reached no node past the mouth after the apex)")
    rows = [
        ("soil delivered past the mouth", f"{r['delivered_soil']:,.0f} m3 of solids",
         ZHOUQU["delivered"]),
        ("growth: delivered / step-1 soil", growth, ""),
        ("growth: delivered / moving at start", start_text, ""),
        ("peak speed at the valley mouth", f"{r['peak_mouth_speed']:.1f} m/s",
         ZHOUQU["front_speed"]),
        ("front speed, mouth to runout", speed, ZHOUQU["front_mean_speed"]),
        ("runout beyond the mouth", f"{r['runout_beyond_mouth']:,.0f} m", ZHOUQU["runout"]),
        (f"deposit (net rise >= {r['deposit_threshold']:g} m)",
         f"{r['deposit_volume']:,.0f} m3 on {r['deposit_area']:,.0f} m2{zones}",
         ZHOUQU["deposit"]),
    ]
    lines.append(f"  {'':36s}{'this run':34s}Zhouqu, 2010 (docs/model.md Section 11)")
    for label, ours, theirs in rows:
        # a long figure keeps at least two spaces before the Zhouqu column
        lines.append(f"  {label:36s}{ours:34s}{'  ' if len(ours) >= 34 else ''}{theirs}")
    lines.append(f"  nodes {r['nodes']}, peak particles {r['peak_particles']}, "
                 f"wall {r['wall_time']:.0f} s ({r['wall_per_minute']:.1f} s per simulated "
                 f"minute of rain), budget error {r['relative_error']:.1e}")
    return "\n".join(lines)
