"""The parameters of :class:`.DebrisFlowParticles`: checked, defaulted, normalised.

:func:`configure` takes the grid and the component's keyword arguments and
returns them in the forms the component keeps (:class:`Configuration`: the
:class:`.solver.arrays.Physics` record, the string options, per-node arrays, the
:class:`.rain.Rain`). It checks every parameter, and then the grid's input
fields, before the component writes any field, and raises ``TypeError`` or
``ValueError`` naming the parameter or field (see :mod:`.validate`). The
defaults live in the component's signature, where users and ``case.py`` read
them; only the defaults that depend on the grid or on another parameter are
made here.
"""

from dataclasses import dataclass

import numpy as np

from ..grid.fields import LOOSE, RAIN, RELEASE, WATER
from ..grid.rain import Rain
from ..solver.arrays import Physics, erosion_law_code, pressure_code, relation_code
from ..grid.validate import (
    node_parameter,
    require_bed,
    require_choice,
    require_number,
    require_raster,
    require_source,
    require_supported_boundaries,
)

#: ``particle_height`` left None: this fraction of the thickest released or
#: added layer (4 particles per d0**2 there, about 2 apart on a side) ...
PARTICLE_HEIGHT_FRACTION = 0.25
#: ... or this (m) when there is no such layer yet.
DEFAULT_PARTICLE_HEIGHT = 0.5
#: ... but no more than makes this many particles of the whole volume: at
#: St. Helens the runout was 747 m with 57 particles (h0 3.92 m), 797 m with
#: 100 (2.25 m), 800 m with 200 (1.12 m), means over three seeds.
MIN_RELEASE_PARTICLES = 100


@dataclass(frozen=True, eq=False)
class Configuration:
    """The checked parameters, as the component keeps them."""

    physics: Physics
    #: The string choices and the densities, as the properties report them.
    options: dict
    manning_n: np.ndarray
    critical_slope: np.ndarray
    bed_critical_slope: np.ndarray
    bed_saturation: float
    diffusion_coefficient: float
    #: tau_0 of the in-situ bed (Pa) at each node (the shear erosion law)
    bed_critical_shear_stress: np.ndarray
    seed_jitter: float
    relaxation_steps: int
    seed: int
    arrival_depth: float
    rain: Rain


def require_grid(grid):
    """A raster with square cells and the two required fields.

    Checked before Landlab's ``Component.__init__``, which would otherwise
    report a missing field in its own words.
    """
    require_raster(grid)
    for name in ("topographic__elevation", "soil__depth"):
        if name not in grid.at_node:
            raise ValueError(f"{name}: required node field is missing from the grid")


def default_particle_height(grid, particle_spacing=None):
    """``particle_height`` when left None: a fraction of the thickest layer, or less.

    ``PARTICLE_HEIGHT_FRACTION`` of the thickest released or added layer,
    but no more than makes ``MIN_RELEASE_PARTICLES`` particles of the whole
    volume (``volume / (MIN_RELEASE_PARTICLES * d0**2)``): a thick, compact
    release (St. Helens: 22,481 m3, 15.7 m at its thickest, on 30 cells) is
    otherwise a few dozen particles, too few for its runout to have
    converged (docs/parameters.md, Resolution).
    """
    core = grid.core_nodes
    thickest = 0.0
    volume = 0.0
    for name in (RELEASE, WATER):
        if name in grid.at_node:
            values = np.asarray(grid.at_node[name])[core]
            values = values[np.isfinite(values)]
            if values.size:
                thickest = max(thickest, float(values.max()))
                volume += float(values[values > 0.0].sum())
    if thickest > 0.0:
        d0 = grid.dx if particle_spacing is None else particle_spacing
        volume *= grid.dx * grid.dy
        return min(PARTICLE_HEIGHT_FRACTION * thickest,
                   volume / (MIN_RELEASE_PARTICLES * d0 * d0))
    return DEFAULT_PARTICLE_HEIGHT


def configure(grid, *, manning_n, critical_slope, bed_critical_slope, bed_saturation,
              bed_layer_thickness, rainfall_intensity, runoff_coefficient, rain_particle_depth,
              diffusion_coefficient, max_concentration, critical_slope_relation,
              particle_spacing, particle_height, water_density, sediment_density, grav_accel,
              courant_number, pressure_model, hydraulic_radius, gravity_model, kernel_support,
              smoothing_length, yield_exponent, settle_time, relaxation_steps, seed_jitter,
              seed, arrival_depth, erosion_law="shear", erosion_coefficient=0.0,
              bed_critical_shear_stress=0.0, runoff_model="particles",
              runoff_handover_depth=None):
    """Check the keyword arguments of :class:`.DebrisFlowParticles`, then its input fields.

    The parameters are those of the component (its docstring describes them;
    None where it allows None). Reads the grid and writes nothing to it.

    Returns
    -------
    Configuration
    """
    checked = {
        **_bed_and_exchange(grid, manning_n, critical_slope, bed_critical_slope,
                            bed_saturation, bed_layer_thickness, diffusion_coefficient,
                            erosion_law, erosion_coefficient, bed_critical_shear_stress,
                            max_concentration, critical_slope_relation),
        **_particles_and_material(grid, particle_spacing, particle_height, water_density,
                                  sediment_density, grav_accel),
        **_scheme(courant_number, pressure_model, hydraulic_radius, gravity_model,
                  kernel_support, smoothing_length, yield_exponent, settle_time),
        **_seeding(relaxation_steps, seed_jitter, seed, arrival_depth),
    }
    rain = Rain(grid, rainfall_intensity, runoff_coefficient, rain_particle_depth,
                model=runoff_model, handover_depth=runoff_handover_depth)
    _check_input_fields(grid)
    return Configuration(
        physics=_physics(checked),
        options={name: checked[name] for name in _OPTIONS},
        manning_n=checked["manning_n"],
        critical_slope=checked["critical_slope"],
        bed_critical_slope=checked["bed_critical_slope"],
        bed_saturation=checked["bed_saturation"],
        diffusion_coefficient=checked["diffusion_coefficient"],
        bed_critical_shear_stress=checked["bed_critical_shear_stress"],
        seed_jitter=checked["seed_jitter"],
        relaxation_steps=checked["relaxation_steps"],
        seed=checked["seed"],
        arrival_depth=checked["arrival_depth"],
        rain=rain,
    )


#: The string choices and the densities, kept as given (``Configuration.options``).
_OPTIONS = ("critical_slope_relation", "pressure_model", "hydraulic_radius", "gravity_model",
            "smoothing_length", "erosion_law", "water_density", "sediment_density")


def _bed_and_exchange(grid, manning_n, critical_slope, bed_critical_slope, bed_saturation,
                      bed_layer_thickness, diffusion_coefficient, erosion_law,
                      erosion_coefficient, bed_critical_shear_stress, max_concentration,
                      critical_slope_relation):
    """The bed's friction and strength, and its exchange of soil with the flow, checked."""
    manning = node_parameter("manning_n", manning_n, grid, 0.0)
    icr = node_parameter("critical_slope", critical_slope, grid, 0.0, low_open=True)
    if bed_critical_slope is None:
        icr_bed = icr.copy()
    else:
        icr_bed = node_parameter("bed_critical_slope", bed_critical_slope,
                                 grid, 0.0, low_open=True)
    saturation = require_number("bed_saturation", bed_saturation, low=0.0, high=1.0)
    layer_thickness = require_number("bed_layer_thickness", bed_layer_thickness, low=0.0,
                                     low_open=True)
    diffusion = require_number("diffusion_coefficient", diffusion_coefficient, low=0.0)
    law = require_choice("erosion_law", erosion_law, {"shear", "mixing"})
    epsilon = require_number("erosion_coefficient", erosion_coefficient, low=0.0, high=1.0)
    tau_bed = node_parameter("bed_critical_shear_stress", bed_critical_shear_stress, grid, 0.0)
    c_max = require_number("max_concentration", max_concentration, low=0.0, high=1.0,
                           low_open=True, high_open=True)
    relation = require_choice("critical_slope_relation", critical_slope_relation,
                              {"linear", "takahashi"})
    return {"manning_n": manning, "critical_slope": icr, "bed_critical_slope": icr_bed,
            "bed_saturation": saturation, "bed_layer_thickness": layer_thickness,
            "diffusion_coefficient": diffusion, "erosion_law": law,
            "erosion_coefficient": epsilon, "bed_critical_shear_stress": tau_bed,
            "max_concentration": c_max, "critical_slope_relation": relation}


def _particles_and_material(grid, particle_spacing, particle_height, water_density,
                            sediment_density, grav_accel):
    """The particles' size (by default from the grid and its sources), the densities and
    gravity, checked."""
    if particle_spacing is None:
        particle_spacing = grid.dx
    d0 = require_number("particle_spacing", particle_spacing, low=0.0, low_open=True)
    if particle_height is None:
        particle_height = default_particle_height(grid, d0)
    h0 = require_number("particle_height", particle_height, low=0.0, low_open=True)
    rho_w = require_number("water_density", water_density, low=0.0, low_open=True)
    rho_s = require_number("sediment_density", sediment_density, low=rho_w, low_open=True)
    g = require_number("grav_accel", grav_accel, low=0.0, low_open=True)
    return {"particle_spacing": d0, "particle_height": h0, "water_density": rho_w,
            "sediment_density": rho_s, "grav_accel": g}


def _scheme(courant_number, pressure_model, hydraulic_radius, gravity_model, kernel_support,
            smoothing_length, yield_exponent, settle_time):
    """The numerical scheme's choices and constants, checked."""
    courant = require_number("courant_number", courant_number, low=0.0, high=0.5,
                             low_open=True)
    pressure = require_choice("pressure_model", pressure_model, {"sph", "balanced", "paper"})
    radius = require_choice("hydraulic_radius", hydraulic_radius, {"depth", "spacing"})
    gravity = require_choice("gravity_model", gravity_model, {"projected", "small_slope"})
    support = require_number("kernel_support", kernel_support, low=2.0, high=4.0)
    if smoothing_length is None:
        smoothing_length = "variable" if pressure == "sph" else "fixed"
    smoothing = require_choice("smoothing_length", smoothing_length, {"variable", "fixed"})
    if smoothing == "variable" and pressure == "paper":
        raise ValueError('smoothing_length: "variable" needs pressure_model="sph"')
    m = require_number("yield_exponent", yield_exponent, low=0.0, high=1.0)
    settle = require_number("settle_time", settle_time, low=0.0)
    return {"courant_number": courant, "pressure_model": pressure,
            "hydraulic_radius": radius, "gravity_model": gravity, "kernel_support": support,
            "smoothing_length": smoothing, "yield_exponent": m, "settle_time": settle}


def _seeding(relaxation_steps, seed_jitter, seed, arrival_depth):
    """How sources become particles (relaxation, jitter, random seed) and the arrival
    depth, checked."""
    if isinstance(relaxation_steps, bool) or not isinstance(relaxation_steps, (int, np.integer)):
        raise TypeError("relaxation_steps: expected an integer")
    if relaxation_steps < 0:
        raise ValueError(f"relaxation_steps: must be >= 0, got {relaxation_steps}")
    jitter = require_number("seed_jitter", seed_jitter, low=0.0, high=0.45)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError("seed: expected an integer")
    arrival = require_number("arrival_depth", arrival_depth, low=0.0, low_open=True)
    return {"relaxation_steps": int(relaxation_steps), "seed_jitter": jitter, "seed": seed,
            "arrival_depth": arrival}


def _check_input_fields(grid):
    """The grid's boundaries, bed and source fields, checked (after the parameters)."""
    require_supported_boundaries(grid)
    require_bed(grid)
    for name in (RELEASE, WATER, RAIN, LOOSE):
        if name in grid.at_node:
            require_source(grid, name)


def _physics(checked):
    """The :class:`.solver.arrays.Physics` record of the ``checked`` parameters."""
    pressure = checked["pressure_model"]
    return Physics(
        grav_accel=checked["grav_accel"],
        particle_spacing=checked["particle_spacing"],
        particle_height=checked["particle_height"],
        max_concentration=checked["max_concentration"],
        density_ratio=checked["sediment_density"] / checked["water_density"] - 1.0,
        relation=relation_code(checked["critical_slope_relation"]),
        yield_exponent=checked["yield_exponent"],
        pressure_model=pressure_code(pressure),
        hydraulic_radius_is_depth=checked["hydraulic_radius"] == "depth",
        project_on_slope=checked["gravity_model"] == "projected",
        kernel_support=checked["kernel_support"],
        courant_number=checked["courant_number"],
        settle_time=checked["settle_time"],
        diffusion=checked["diffusion_coefficient"],
        bed_layer_thickness=checked["bed_layer_thickness"],
        variable_smoothing=checked["smoothing_length"] == "variable",
        well_balanced=pressure == "balanced",
        erosion_law=erosion_law_code(checked["erosion_law"]),
        erosion_coefficient=checked["erosion_coefficient"],
        bed_saturation=checked["bed_saturation"],
    )
