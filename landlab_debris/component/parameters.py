"""The parameters of :class:`.DebrisFlowParticles` as it keeps and reports them.

:func:`.config.configure` checks and normalises the keyword arguments; the
component keeps what it returns (:meth:`ParametersMixIn._keep_parameters`)
and reports each parameter as a read-only property of its keyword's name:
per-node ones as read-only views of node arrays, the string choices and the
densities as they were given. The small property makers here serve the other
parts of the component too.
"""

from operator import attrgetter

import numpy as np


def _read_only(array):
    view = array.view()
    view.flags.writeable = False
    return view


# The read-only properties below are one line each: what they return, and their docstring.
def _value(path, doc):
    """A property that returns the attribute at ``path`` (dotted: ``"_physics.grav_accel"``)."""
    return property(attrgetter(path), doc=doc)


def _node_array(path, doc):
    """A property that returns a read-only view of the node array at ``path``."""
    get = attrgetter(path)
    return property(lambda self: _read_only(get(self)), doc=doc)


def _option(name, doc):
    """A property that returns the option ``name`` (a choice or a density) as it was given."""
    return property(lambda self: self._options[name], doc=doc)


class ParametersMixIn:
    """The parameters of :class:`.DebrisFlowParticles`, read-only, as checked and normalised
    at construction."""

    def _keep_parameters(self, config):
        """Keep the checked parameters of ``config`` (a :class:`.config.Configuration`)."""
        self._physics = config.physics
        self._options = config.options
        self._manning_n = config.manning_n
        self._critical_slope = config.critical_slope
        self._bed_critical_slope = config.bed_critical_slope
        self._diffusion_coefficient = config.diffusion_coefficient
        self._bed_critical_shear_stress = config.bed_critical_shear_stress
        self._jitter = config.seed_jitter
        self._relaxation_steps = config.relaxation_steps
        self._arrival_depth = config.arrival_depth
        self._rng = np.random.default_rng(config.seed)

    manning_n = _node_array("_manning_n", "Manning coefficient at each node (s m^-1/3), read-only.")
    critical_slope = _node_array(
        "_critical_slope",
        "Critical deposition gradient at max_concentration, at each node, read-only.")
    bed_critical_slope = _node_array(
        "_bed_critical_slope",
        "Strength of the in-situ bed as a critical slope, at each node, read-only.")
    bed_saturation = _value("_bed.saturation",
                            "Fraction of the in-situ pore space that holds free water.")
    bed_layer_thickness = _value("_physics.bed_layer_thickness",
                                 "Top layer of the bed (m) that a flow must dilute to erode it.")
    diffusion_coefficient = _value("_diffusion_coefficient",
                                   "Soil-water mixing coefficient D (m2/s).")
    max_concentration = _value("_physics.max_concentration",
                               "Soil concentration of the loose deposit, c_max.")
    particle_spacing = _value("_physics.particle_spacing", "Particle spacing d0 (m).")
    particle_height = _value("_physics.particle_height", "Nominal particle height h0 (m).")
    grav_accel = _value("_physics.grav_accel", "Gravitational acceleration (m/s2).")
    courant_number = _value("_physics.courant_number", "Courant number of the time step.")
    water_density = _option("water_density", "Water density (kg/m3).")
    sediment_density = _option("sediment_density", "Sediment density (kg/m3).")
    pressure_model = _option("pressure_model", '"sph", "balanced" or "paper".')
    smoothing_length = _option("smoothing_length", '"variable" or "fixed".')
    hydraulic_radius = _option("hydraulic_radius", '"depth" or "spacing".')
    gravity_model = _option("gravity_model", '"projected" or "small_slope".')
    arrival_depth = _value(
        "_arrival_depth",
        "Flow depth (m) at which a node counts as reached, for the arrival time.")
    critical_slope_relation = _option("critical_slope_relation", '"linear" or "takahashi".')
    erosion_law = _option("erosion_law", '"shear" or "mixing".')
    erosion_coefficient = _value("_physics.erosion_coefficient",
                                 "Erosion coefficient of the shear law (1).")
    bed_critical_shear_stress = _node_array(
        "_bed_critical_shear_stress",
        "Critical shear stress of the in-situ bed under no load (Pa), at each node, read-only.")

