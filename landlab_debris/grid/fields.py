"""The node fields of :class:`.DebrisFlowParticles`: Landlab's ``_info`` table.

The component assigns this dict as its ``_info``, so that Landlab's machinery
(``input_var_names``, ``output_var_names``, ``initialize_output_fields``,
``var_help``) reads it there; docs/fields.md describes the same fields. The
names of the optional input fields are constants, for the modules that check
and seed them.
"""

#: Soil that fails and moves at the next step (taken out of ``soil__depth``).
RELEASE = "debris_flow__release_thickness"
#: Water on the surface: with ``runoff_model="grid"`` the grid's sheet of runoff (written
#: after every step; what another component changes there joins or leaves the sheet), with
#: ``"particles"`` seeded as water particles at the next step. (Its ``doc`` below is
#: Landlab's own, word for word, as every shared field's; docs/fields.md says the rest.)
WATER = "surface_water__depth"
#: Rain (mm/hr) added to the component's ``rainfall_intensity``.
RAIN = "rainfall__flux"
#: Loose deposit (left by flows) at the top of ``soil__depth``.
LOOSE = "debris_flow__loose_deposit_thickness"

#: Name of the node field of :func:`.workflows.synthetic.catchment` that
#: holds the zone codes (:func:`.io.summary.by_zone` reads it).
ZONE = "catchment__zone"
#: Zone codes of :func:`.workflows.synthetic.catchment`: slopes and ridges,
#: the floor of an upper branch, the floor of the lower channel, the fan
#: below the valley mouth.
HILLSLOPE, BRANCH, CHANNEL, FAN = 0, 1, 2, 3
#: Names of the zone codes.
ZONES = {HILLSLOPE: "hillslope", BRANCH: "upper branches", CHANNEL: "lower channel", FAN: "fan"}

FIELDS = {
    "topographic__elevation": {
        "dtype": float,
        "intent": "inout",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Land surface topographic elevation",
    },
    "soil__depth": {
        "dtype": float,
        "intent": "inout",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Depth of soil or weathered bedrock",
    },
    RELEASE: {
        "dtype": float,
        "intent": "inout",
        "optional": True,
        "units": "m",
        "mapping": "node",
        "doc": "Thickness of soil that fails and starts to move at the next step",
    },
    RAIN: {
        "dtype": float,
        "intent": "in",
        "optional": True,
        "units": "mm/hr",
        "mapping": "node",
        "doc": "Depth of water delivered per unit time in each storm",
    },
    LOOSE: {
        "dtype": float,
        "intent": "inout",
        "optional": True,
        "units": "m",
        "mapping": "node",
        "doc": "Thickness of loose deposit, left by debris flows, at the top of soil__depth",
    },
    WATER: {
        "dtype": float,
        "intent": "inout",
        "optional": True,
        "units": "m",
        "mapping": "node",
        "doc": "Depth of water on the surface",
    },
    "debris_flow__flow_depth": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Depth of moving debris-flow material",
    },
    "debris_flow__speed": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m/s",
        "mapping": "node",
        "doc": "Depth-averaged speed of moving debris-flow material",
    },
    "debris_flow__max_flow_depth": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Largest debris-flow depth since the event began",
    },
    "debris_flow__max_speed": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m/s",
        "mapping": "node",
        "doc": "Largest debris-flow speed since the event began",
    },
    "debris_flow__max_momentum_flux": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m3/s2",
        "mapping": "node",
        "doc": "Largest debris-flow momentum flux h v**2 since the event began",
    },
    "debris_flow__arrival_time": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "s",
        "mapping": "node",
        "doc": "Time since the event began at which the flow depth first reached "
               "arrival_depth (NaN where it never did)",
    },
    "debris_flow__net_bed_change": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Deposit minus erosion since the event began (vertical; > 0 where the "
               "bed rose)",
    },
    "debris_flow__deposit_thickness": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Cumulative thickness deposited on the bed since the event began",
    },
    "debris_flow__erosion_depth": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "m",
        "mapping": "node",
        "doc": "Cumulative thickness of bed released or entrained since the event began",
    },
    "debris_flow__soil_concentration": {
        "dtype": float,
        "intent": "out",
        "optional": False,
        "units": "-",
        "mapping": "node",
        "doc": "Depth-averaged soil volume concentration of moving material",
    },
}
