"""The Landlab component: fields in, particles stepped, fields out.

A thin class over its parts (the kernels in :mod:`.physics`, the stepping in
:mod:`.solver`, fields, checks and seeding in :mod:`.grid`), whose methods come
from mix-ins, one job each: :mod:`.parameters`, :mod:`.inputs` (and the budget),
:mod:`.rainfall`, :mod:`.stepping`, :mod:`.outputs`, :mod:`.events`,
:mod:`.snapshot` and :mod:`.state`."""

import inspect

import numpy as np
from landlab import Component

from .config import (  # noqa: F401  (the two defaults the class docstring names, as before)
    DEFAULT_PARTICLE_HEIGHT,
    PARTICLE_HEIGHT_FRACTION,
    configure,
    require_grid,
)
from .events import EventsMixIn
from ..grid.fields import FIELDS, LOOSE, RAIN
from ..grid.sources import WATER_RELAXATION  # noqa: F401  (as before)
from ..grid.validate import require_number
from .inputs import InputsMixIn
from .outputs import OutputsMixIn
from .parameters import ParametersMixIn
from ..physics.terrain import node_codes
from .rainfall import RainfallMixIn
from .snapshot import SnapshotMixIn, random_generator  # noqa: F401  (where it was)
from ..solver.arrays import RasterGeometry
from ..solver.bed import Bed
from ..solver.solver import ParticleSolver
from .state import SaveAndLoadMixIn
from .stepping import SteppingMixIn


class DebrisFlowParticles(ParametersMixIn, InputsMixIn, RainfallMixIn, SteppingMixIn,
                          OutputsMixIn, EventsMixIn, SnapshotMixIn, SaveAndLoadMixIn,
                          Component):
    r"""Debris-flow runout, entrainment and deposition with depth-integrated particles.

    The flow is a set of particles, each a column of soil-water mixture of
    volume :math:`V_j` and soil concentration :math:`c_j`, moving over the
    bed surface ``topographic__elevation`` with the momentum balance of
    Eq. (1) of the paper,

    .. math::

        \frac{D\mathbf{v}}{Dt} = -g\nabla z_s - g \nabla h
        - \frac{\boldsymbol{\tau}_b}{\rho h},
        \qquad
        \boldsymbol{\tau}_b = \left(\rho g R_h i_{cr}(c) |v|^m
        + \rho g \frac{n^2}{R_h^{1/3}} |v|^2\right) \frac{\mathbf{v}}{|\mathbf{v}|},

    where the flow depth is the kernel sum :math:`h_i = \sum_j V_j W(r_{ij})`
    and its gradient is the SPH pair force (the paper's pair force as an
    option). The bed (``soil__depth``) is stable where it lies: it moves only
    when released (``debris_flow__release_thickness``) or entrained by a flow;
    particles held at rest by the yield term join it.

    Material enters at the start of each :meth:`run_one_step`: ``debris_flow__release_thickness``
    is taken out of ``soil__depth``, moves as particles with the bed's concentration
    (``max_concentration`` for in-situ soil) and is set to zero. ``surface_water__depth`` is the
    grid's sheet of runoff (``runoff_model="grid"``; the particles' depth is
    ``debris_flow__flow_depth``), written after each call: what another component raised or
    lowered there since (infiltration) joins or leaves the sheet (docs/model.md Section 8a).
    With ``"particles"`` it becomes water particles (c = 0) and is set to zero. Only core
    nodes release or take water: a positive value of either field on a boundary node raises
    ``ValueError`` naming the field and the first such node.

    Soil and water mix (``diffusion_coefficient`` D > 0): neighbouring
    particles swap equal volumes of mixture as :math:`\partial c/\partial t =
    D \nabla^2 c`. The flow erodes its bed where its basal shear stress
    exceeds the bed's critical shear stress, towards Takahashi's equilibrium
    concentration, and lays soil down above it (``erosion_law="shear"``, the
    default: docs/model.md Section 6b). With ``erosion_law="mixing"`` (the
    paper's), a moving particle of depth h takes up bed soil at a
    flux of :math:`(D/h)(c_{lim} - c)` per unit bed area, towards the most it
    can carry on the slope: Takahashi's equilibrium concentration
    :math:`i_{cr}^{-1}(S)`, or less where the in-situ bed is stronger
    (``bed_critical_slope``). What it takes up counts against that limit
    with the water it brings, so a thin film takes up a skin of soil, not a
    hillside, and the uptake does not depend on the particle size. Particles
    that come to rest join the bed as loose deposit, saturated soil at
    ``max_concentration`` spread over the nodes under their kernel (the rest
    of their water stays in the flow); still water takes up no bed, and a
    flow erodes loose deposit before in-situ soil.

    Thicknesses: every field holds vertical thicknesses (m), as Landlab's
    ``soil__depth`` does; on slopes the model uses the bed-normal depth
    (vertical times :math:`\cos\phi`) for the pressure and the friction
    itself.

    Closed nodes are walls; particles that reach an open boundary node leave
    and are tallied in :attr:`budget`. If another component changed
    ``soil__depth`` between two calls, the next call starts from the changed
    bed and the budget reports the change as external.

    Parameters
    ----------
    grid : RasterModelGrid
        A raster with square cells.
    manning_n : float or array_like, optional
        Manning coefficient n (s m^-1/3), scalar or one value per node.
    critical_slope : float or array_like, optional
        Critical deposition gradient of the loose deposit i_cr at
        ``max_concentration`` (tan of the repose angle), scalar or per node:
        the yield of the moving material, and the strength of the deposits
        that flows leave.
    bed_critical_slope : float or array_like, optional
        Strength of the in-situ bed (what ``soil__depth`` held before any
        flow) as a critical slope, scalar or per node; by default
        ``critical_slope`` (the paper's model, where the bed is the valley's
        loose deposit). A flow erodes in-situ soil only while it can dilute it
        below the concentration whose ``i_cr`` (this relation scaled to
        ``bed_critical_slope``) holds it on the slope, so a stronger bed loses
        less, and a bed at least as steep as its slope loses nothing.
    bed_saturation : float, optional
        Fraction (0 to 1) of the in-situ soil's pore space that holds free
        water; the rest is air, or water held by suction, that no flow can
        use. Eroded in-situ soil brings that water into the flow, so with 0 the
        soil a flow takes up is bounded by the flow's own water, and with 1 a
        saturated bed on a slope steeper than its critical slope is eroded
        without bound (Takahashi). Released soil moves saturated: the water
        its pores lack is counted as added water (the water that made it
        fail). Deposits are saturated.
    bed_layer_thickness : float, optional
        Thickness (m) of the bed's top layer that a flow must dilute to set it
        moving, a few grain sizes: a flow of depth h erodes a bed gentler
        than its critical slope only while it can dilute that layer, mixed
        with itself, below the concentration that holds the layer, so a film
        much thinner than it leaves such a bed alone.
    rainfall_intensity : float or array_like, optional
        Rain (mm/hr) on the core nodes, scalar or per node, added to the
        optional field ``rainfall__flux``; settable between calls, so that a
        hyetograph is a loop. The rain of every 5 s of simulated time
        (:data:`.rain.RAIN_INTERVAL`) is added at its end, so the flow does
        not depend on the length of the calls. :meth:`add_rainfall` adds a
        cumulative depth at once.
    runoff_coefficient : float or array_like, optional
        Fraction (0 to 1) of the rain that runs off as surface water, scalar
        or per node; the rest infiltrates and leaves the model.
    rain_particle_depth : float, optional
        Hold-back depth (m): the runoff a dry cell gathers before it starts a
        film of water particles. On a wet cell (one the flow covers) runoff
        joins the particles there as it falls, and when the rain stops every
        cell's remainder enters the flow, so this bounds what is pending
        (``budget.water.pending``) at any time. Smaller: dry cells start
        their films sooner, as more and smaller particles (the run costs
        more).
    runoff_model : {"particles", "grid"}, optional
        Where runoff flows until it is part of the particles' flow: it waits
        on its cell as above (default), or (``"grid"``) flows at once as a
        sheet on the nodes (Landlab's ``OverlandFlow`` scheme, without its
        Froude cap), drains and ponds there, and becomes particles, with its
        volume and momentum, where they wet it or where it holds
        ``rain_particle_depth`` over loose deposit or a bed it would erode
        (docs/model.md Section 8).
    runoff_handover_depth : float, optional
        Depth (m) at which the sheet becomes particles anywhere; None
        (default): never by depth alone.
    diffusion_coefficient : float, optional
        Soil-water mixing coefficient D (m2/s); the default is the field value
        of a follow-up study with this model. It sets the mixing between
        particles (:math:`\partial c/\partial t = D \nabla^2 c`) and the
        uptake of bed soil across the flow depth h, a soil flux of
        :math:`(D/h)(c_{lim} - c)` per unit bed area; 0 turns mixing and
        entrainment off.
    max_concentration : float, optional
        Soil volume concentration of the loose deposit, c_max.
    critical_slope_relation : {"linear", "takahashi"}, optional
        Shape of i_cr(c) between i_cr(0) = 0 and i_cr(c_max) = critical_slope.
    particle_spacing : float, optional
        d0 (m), the lateral size of a particle and the kernel scale; defaults
        to the node spacing. It sets the resolution in plan: the smallest
        smoothing length (``kernel_support * d0 / 2``), hence how sharply
        fronts and the flow's edges are resolved, and the time step (which
        scales with d0).
    particle_height : float, optional
        h0 (m): the nominal particle volume is ``h0 * d0**2``. It sets the
        resolution in depth: a layer of thickness ``t`` becomes about
        ``t / h0`` particles per ``d0**2``, and a flow thinner than about
        ``h0`` is resolved by particles further apart than d0 (the variable
        smoothing length then follows them). The cost grows as ``1 / h0``.
        Default (None): ``PARTICLE_HEIGHT_FRACTION`` (1/4) of the thickest
        layer of ``debris_flow__release_thickness`` or
        ``surface_water__depth`` on the grid when the component is built (4
        particles per ``d0**2`` where the material is thickest), but no
        more than makes ``MIN_RELEASE_PARTICLES`` (100) particles of their
        whole volume (a thick, compact slide is otherwise too few particles
        for its runout to converge: docs/parameters.md, Resolution), or
        ``DEFAULT_PARTICLE_HEIGHT`` (0.5 m) if there is none then. Set it
        explicitly when material is added later, or when comparing runs.
    water_density, sediment_density : float, optional
        rho_w and rho_s (kg/m3).
    grav_accel : float, optional
        g (m/s2).
    courant_number : float, optional
        C in the time step ``dt <= C H / max_i (sqrt(g h_i) + max_j |v_i - v_j|)``,
        H the fixed smoothing length (half the kernel support; ``d0`` at
        the default ``kernel_support``) and j the neighbours of i: the
        speed of the flow as a whole does not shorten it, only its waves
        and its shear; a particle also crosses at most half a grid cell per
        step. The default 0.4: every physics check passes at 0.4 and at
        0.2 (the dam break and Mangeney's incline up to 0.7, a lake at rest
        at one or two particles per cell for minutes up to 0.5), and the
        soil a one-hour two-step event delivers is the same at 0.2 and 0.4
        within the spread of its seeds (docs/model.md Section 9).
    pressure_model : {"sph", "balanced", "paper"}, optional
        Shallow-water SPH (default), its well-balanced form (``"balanced"``:
        the gradient of the free surface, bed included, so that a lake with a
        flat surface is at rest over any bed; fixed smoothing length by
        default; docs/model.md Section 3) or the paper's pair force (stable
        only on a hexagonal packing of one particle per d0**2).
    hydraulic_radius : {"depth", "spacing"}, optional
        R_h = local depth (default; the rest threshold is then exactly i_cr)
        or R_h = d0 (the paper's literal choice).
    gravity_model : {"projected", "small_slope"}, optional
        Project gravity and the yield term onto the bed (exact Coulomb
        acceleration on steep slopes) or use the small-slope form.
    kernel_support : float, optional
        Kernel support in units of d0 (2 to 4): the fixed smoothing length,
        and the smallest variable one, is ``kernel_support * d0 / 2``.
    smoothing_length : {"variable", "fixed"}, optional
        ``"variable"`` (default with ``pressure_model="sph"``): each particle's
        H follows the local particle spacing, ``sqrt(2 V / h)``, between the
        fixed value and 4 d0, so that thin, sparse fronts read their true
        depth instead of the depth floor ``0.56 h0`` of a fixed kernel
        (docs/model.md Sections 1 and 3). ``"fixed"`` (the only choice with
        ``pressure_model="paper"``): ``kernel_support * d0 / 2`` everywhere;
        it is as good where the flow is everywhere thicker than about
        ``particle_height`` (e.g. a lake, a thick slide), a little cheaper,
        and it overstates thin fronts and the wetted area.
    yield_exponent : float, optional
        m in Eq. (3).
    settle_time : float, optional
        Time (s) a particle's body of flow must have been still before a
        particle of it that the yield holds at rest joins the bed, at
        ``max_concentration`` with the water of its pores (the rest of its
        water stays in the flow as a water particle). A body is the soil
        particles linked within the pair forces' reach; it is still while
        no more than a tenth of its volume moves faster than ``0.1 sqrt(g
        h)``, so a front that pauses while the flow behind it moves stays
        in the flow, part of its pressure field. A deposit of the event that
        a dense moving flow runs into (one at least as concentrated as the
        most it could carry on that slope, fast enough to run up the
        deposit) is taken back into the flow as particles, so deposits are
        not walls. The runout hardly depends on ``settle_time``; a longer
        one delays the rest (docs/parameters.md).
    relaxation_steps : int, optional
        Largest number of pressure-only steps (FIRE energy minimisation) that
        relax each new batch of particles inside the cells it was seeded in,
        before it joins the flow at rest; it stops earlier once the batch is
        in equilibrium (every pressure acceleration below 3e-6 g; a 20 x 20
        cell lake takes 850-5,200 steps). Fewer steps cost less and leave
        a little sloshing (below 500, a lake at 2 or 3 particles per cell
        moves at about 1e-2 m/s). 0 skips the relaxation.
    seed_jitter : float, optional
        Random displacement of seeded particles, as a fraction of their
        spacing (0 to 0.45).
    seed : int, optional
        Seed of the random numbers used for seeding.
    arrival_depth : float, optional
        Flow depth (m, vertical) at which a node counts as reached by the
        flow, for ``debris_flow__arrival_time``.
    erosion_law : {"shear", "mixing"}, optional
        How a flow exchanges soil with its bed (docs/model.md Section 6b).
        ``"shear"`` (default): the bed is eroded where the flow's basal shear
        stress (its own Coulomb and Manning terms) exceeds the bed's critical
        shear stress, at :math:`\varepsilon u_* (1 - \tau_c/\tau_b)`,
        towards Takahashi's equilibrium concentration, and a flow richer
        than that lays soil down. ``"mixing"``: the paper's exchange at
        :math:`(D/h)(c_{lim} - c)` described above.
    erosion_coefficient : float, optional
        :math:`\varepsilon` of the shear law (0 to 1): the bed is lowered at
        this fraction of the shear velocity at large excess stress. 0 turns
        the shear law's exchange off.
    bed_critical_shear_stress : float or array_like, optional
        :math:`\tau_0` (Pa) of the in-situ bed, scalar or per node: its
        critical shear stress under no load (cohesion, roots, a vegetated
        surface), to which the shear law adds the friction
        (``bed_critical_slope``) of the load its pore water does not carry
        (``bed_saturation``). Deposits left by flows have none.

    Notes
    -----
    An *event* begins when the component is created and again at each call
    of :meth:`start_event`. The maxima (``debris_flow__max_flow_depth``,
    ``__max_speed``, ``__max_momentum_flux``), ``debris_flow__arrival_time``,
    ``debris_flow__deposit_thickness``, ``debris_flow__erosion_depth`` and
    ``debris_flow__net_bed_change`` describe the event so far: they
    accumulate over every call of :meth:`run_one_step` until
    :meth:`start_event` resets them. To map each of several events, call
    :meth:`start_event` before each one. The budget (:attr:`budget`) always
    counts from the creation of the component. :attr:`is_moving` and
    :attr:`moving_volume` say whether anything still moves;
    :meth:`run_until_rest` runs until nothing does.

    Examples
    --------
    A block of loose soil released on a 30-degree plane slides down, and all
    of its soil is accounted for:

    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab_debris import DebrisFlowParticles
    >>> grid = RasterModelGrid((20, 8), xy_spacing=1.0)
    >>> z = grid.add_field("topographic__elevation", np.tan(np.radians(30)) * grid.y_of_node,
    ...                    at="node")
    >>> soil = grid.add_zeros("soil__depth", at="node")
    >>> block = (grid.y_of_node > 12) & (grid.y_of_node < 17) & (grid.status_at_node == 0)
    >>> soil[block] = 1.0
    >>> z += soil
    >>> release = grid.add_zeros("debris_flow__release_thickness", at="node")
    >>> release[block] = 1.0
    >>> flow = DebrisFlowParticles(grid, critical_slope=0.3, particle_height=0.25)
    >>> flow.run_one_step(1.0)
    >>> flow.number_of_particles > 0
    True
    >>> bool(np.all(grid.at_node["soil__depth"][block] == 0.0))
    True
    >>> flow.budget.soil.relative_error < 1e-12
    True

    References
    ----------
    **Required Software Citation(s) Specific to this Component**

    Zhang, N., Matsushima, T. (2016). Simulation of rainfall-induced debris
    flow considering material entrainment. Engineering Geology 214, 107-115.
    https://doi.org/10.1016/j.enggeo.2016.10.005

    **Additional References**

    Keck, J., Istanbulluoglu, E., Campforts, B., Tucker, G., Horner-Devine,
    A. (2024). A landslide runout model for sediment transport, landscape
    evolution, and hazard assessment applications. Earth Surface Dynamics 12,
    1165-1191. https://doi.org/10.5194/esurf-12-1165-2024
    """

    _name = "DebrisFlowParticles"

    _unit_agnostic = False

    _cite_as = """@article{zhang2016debrisflow,
      author = {Zhang, N. and Matsushima, T.},
      title = {Simulation of rainfall-induced debris flow considering material
               entrainment},
      journal = {Engineering Geology},
      volume = {214},
      pages = {107--115},
      year = {2016},
      doi = {10.1016/j.enggeo.2016.10.005}
    }"""

    _info = FIELDS

    def __init__(
        self,
        grid,
        *,
        manning_n=0.1,
        critical_slope=0.7,
        bed_critical_slope=None,
        bed_saturation=0.0,
        bed_layer_thickness=0.01,
        rainfall_intensity=0.0,
        runoff_coefficient=1.0,
        rain_particle_depth=0.005,
        runoff_model="grid",
        runoff_handover_depth=None,
        diffusion_coefficient=0.004,
        max_concentration=0.6,
        critical_slope_relation="linear",
        particle_spacing=None,
        particle_height=None,
        water_density=1000.0,
        sediment_density=2650.0,
        grav_accel=9.81,
        courant_number=0.4,
        pressure_model="sph",
        hydraulic_radius="depth",
        gravity_model="projected",
        kernel_support=2.0,
        smoothing_length=None,
        yield_exponent=0.01,
        settle_time=0.1,
        relaxation_steps=8000,
        seed_jitter=0.15,
        seed=0,
        arrival_depth=0.1,
        erosion_law="shear",
        erosion_coefficient=0.05,
        bed_critical_shear_stress=100.0,
    ):
        require_grid(grid)
        super().__init__(grid)
        # Every parameter and input field is checked here, before any field changes.
        config = configure(
            grid, manning_n=manning_n, critical_slope=critical_slope,
            bed_critical_slope=bed_critical_slope, bed_saturation=bed_saturation,
            bed_layer_thickness=bed_layer_thickness, rainfall_intensity=rainfall_intensity,
            runoff_coefficient=runoff_coefficient, rain_particle_depth=rain_particle_depth,
            runoff_model=runoff_model, runoff_handover_depth=runoff_handover_depth,
            diffusion_coefficient=diffusion_coefficient, max_concentration=max_concentration,
            critical_slope_relation=critical_slope_relation, particle_spacing=particle_spacing,
            particle_height=particle_height, water_density=water_density,
            sediment_density=sediment_density, grav_accel=grav_accel,
            courant_number=courant_number, pressure_model=pressure_model,
            hydraulic_radius=hydraulic_radius, gravity_model=gravity_model,
            kernel_support=kernel_support, smoothing_length=smoothing_length,
            yield_exponent=yield_exponent, settle_time=settle_time,
            relaxation_steps=relaxation_steps, seed_jitter=seed_jitter, seed=seed,
            arrival_depth=arrival_depth, erosion_law=erosion_law,
            erosion_coefficient=erosion_coefficient,
            bed_critical_shear_stress=bed_critical_shear_stress,
        )
        self._keep_parameters(config)
        geometry = RasterGeometry(float(grid.x_of_node[0]), float(grid.y_of_node[0]),
                                  float(grid.dx), grid.shape[0], grid.shape[1])
        self._solver = ParticleSolver(geometry, self._physics, self._critical_slope)

        new_arrival = "debris_flow__arrival_time" not in grid.at_node
        self.initialize_output_fields()
        if new_arrival:
            grid.at_node["debris_flow__arrival_time"].fill(np.nan)
        self._node_code = node_codes(grid.status_at_node)
        self._bc_code = grid.bc_set_code
        if LOOSE not in grid.at_node:
            grid.add_zeros(LOOSE, at="node")
        self._bed = Bed(grid.at_node["soil__depth"], geometry.cell_area,
                        self._physics.max_concentration, config.bed_saturation,
                        loose=grid.at_node[LOOSE].copy())
        self._rain = config.rain
        self._start_inputs()
        self._time = 0.0
        self._event_start = 0.0
        self._clock = np.zeros(1)
        self._stopped = None  # why the state could not go on, once it could not

    # -- running -----------------------------------------------------------------
    def run_one_step(self, dt):
        """Advance the flow by ``dt`` seconds (sub-stepped internally).

        The flow keeps its own clock: its sub-steps are not cut at the end of
        a call, so the particles end a call at the end of the first sub-step
        at or after it (hundredths of a second later) and the next call goes
        on from there; rain falls for exactly ``dt`` at this call's intensity
        and joins the flow every :data:`.rain.RAIN_INTERVAL` of simulated
        time. The same simulated time in calls of any length gives the same
        flow, to round-off.

        Parameters
        ----------
        dt : float
            Duration (s), > 0.

        Raises
        ------
        ValueError
            For bad input (a field, ``dt``), before any field changes.
        FloatingPointError
            If a sub-step leaves a particle (position, velocity, depth,
            volume) or the bed non-finite: the message names the time and the
            place, the grid fields are put back as they were at the start of
            the call, and every later call raises again.
        """
        dt = require_number("dt", dt, low=0.0, low_open=True)
        self._check_call()
        # Every check has passed: from here on the fields change. A copy of
        # them (a few node arrays: far less than one sub-step) is put back if
        # the state turns non-finite.
        grid = self._grid
        last_good = {name: grid.at_node[name].copy() for name in self._info
                     if name in grid.at_node}
        if grid.bc_set_code != self._bc_code:
            self._node_code = node_codes(grid.status_at_node)
            self._bc_code = grid.bc_set_code
        flux = grid.at_node[RAIN] if RAIN in grid.at_node else None
        self._take_inputs(flux)
        self._run_flow_until(self._time + dt, flux, self._grid_arrays(), last_good)
        self._check_finite_bed(last_good, self._time + dt)
        self._time += dt
        self._write_fields()


def keyword_defaults():
    """The keyword-only parameters of :class:`DebrisFlowParticles` and their defaults.

    Case files and ensembles read it to know which names a ``[flow]`` table
    or a member may set.

    Examples
    --------
    >>> keyword_defaults()["manning_n"]
    0.1
    """
    parameters = inspect.signature(DebrisFlowParticles.__init__).parameters
    return {name: p.default for name, p in parameters.items()
            if p.kind is inspect.Parameter.KEYWORD_ONLY}
