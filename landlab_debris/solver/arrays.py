"""What the solver is given: the raster's geometry, the node arrays and the model constants.

The component builds these from the grid and its parameters
(:mod:`landlab_debris.component.config`); the solver and its kernels read them and
update the node arrays in place.
"""

from dataclasses import dataclass

import numpy as np

from ..physics import erosion
from ..physics.bundles import BedColumns, Constants, NodeParameters, Raster
from ..physics.friction import LINEAR, TAKAHASHI
from ..physics.integrate import REST_FROUDE
from ..physics.sph import MAX_SMOOTHING, PAPER, PAPER_CUTOFF, SPH


@dataclass(frozen=True)
class RasterGeometry:
    """What the kernels need to know of the raster."""

    x0: float
    y0: float
    dx: float
    nrows: int
    ncols: int

    @property
    def cell_area(self):
        return self.dx * self.dx

    def args(self):
        return self.x0, self.y0, self.dx, self.nrows, self.ncols

    @property
    def raster(self):
        """The kernels' bundle of the raster (:class:`.physics.bundles.Raster`)."""
        return Raster(float(self.x0), float(self.y0), float(self.dx), int(self.nrows),
                      int(self.ncols))


@dataclass
class GridArrays:
    """The node arrays a sub-step reads and updates in place."""

    surface: np.ndarray
    thickness: np.ndarray
    deposit: np.ndarray
    erosion: np.ndarray
    max_depth: np.ndarray
    max_speed: np.ndarray
    max_flux: np.ndarray
    arrival: np.ndarray
    node_code: np.ndarray
    manning: np.ndarray
    icr_max: np.ndarray
    icr_bed: np.ndarray
    arrival_depth: float = 0.0
    clock: np.ndarray = None  # [event time (s) at the start of the next sub-step]
    bed_strength: np.ndarray = None  # tau_0 / rho_w of the in-situ bed (m2/s2), shear law

    def node_parameters(self):
        """The kernels' bundle of the per-node parameters (:class:`.physics.bundles.NodeParameters`)."""
        # without the shear law no kernel reads the strength: any float array keeps the type
        strength = self.icr_bed if self.bed_strength is None else self.bed_strength
        return NodeParameters(self.node_code, self.manning, self.icr_max, self.icr_bed, strength)

    def bed_columns(self, bed, cell_area):
        """The kernels' bundle of the bed columns (:class:`.physics.bundles.BedColumns`).

        ``bed`` is the :class:`.bed.Bed` that holds the soil and water of
        the in-situ bed and of the loose deposit.
        """
        return BedColumns(self.thickness, self.surface, bed.soil, bed.water, bed.loose,
                          bed.loose_soil, bed.loose_water, self.erosion, self.deposit,
                          float(cell_area))


@dataclass(frozen=True)
class Physics:
    """Model constants, validated by the component."""

    grav_accel: float
    particle_spacing: float
    particle_height: float
    max_concentration: float
    density_ratio: float  # rho_s / rho_w - 1
    relation: int
    yield_exponent: float
    pressure_model: int
    hydraulic_radius_is_depth: bool
    project_on_slope: bool
    kernel_support: float  # in units of d0
    courant_number: float
    settle_time: float
    diffusion: float  # D (m2/s)
    bed_layer_thickness: float  # top layer a flow must dilute to erode (m)
    variable_smoothing: bool = False  # H_i from the local spacing (SPH only)
    well_balanced: bool = False  # SPH: the free-surface pressure of docs/model.md Section 3
    erosion_law: int = erosion.MIXING  # bed exchange: .physics.erosion.SHEAR or MIXING
    erosion_coefficient: float = 0.0  # epsilon of the shear law
    bed_saturation: float = 0.0  # pore-pressure ratio of the in-situ bed (shear law)

    @property
    def surface_pressure(self):
        """Whether the pair pass returns the well-balanced free-surface gradient."""
        return self.well_balanced and self.pressure_model == SPH

    @property
    def particle_volume(self):
        return self.particle_height * self.particle_spacing**2

    @property
    def smoothing_length(self):
        """The fixed smoothing length (m), and the smallest variable one."""
        return 0.5 * self.kernel_support * self.particle_spacing

    @property
    def max_smoothing_length(self):
        """The largest smoothing length (m) a particle can have."""
        if self.variable_smoothing:
            return max(MAX_SMOOTHING * self.particle_spacing, self.smoothing_length)
        return self.smoothing_length

    @property
    def reach(self):
        """Largest interaction distance (m): the cell size and the ghost reach."""
        r = 2.0 * self.smoothing_length
        if self.pressure_model == PAPER:
            r = max(r, PAPER_CUTOFF * self.particle_spacing)
        return r

    @property
    def constants(self):
        """The kernels' bundle of the constants (:class:`.physics.bundles.Constants`)."""
        return Constants(
            float(self.grav_accel), float(self.particle_spacing), float(self.particle_height),
            float(self.particle_volume), float(self.smoothing_length),
            float(self.max_concentration), float(self.density_ratio), int(self.relation),
            float(self.yield_exponent), bool(self.hydraulic_radius_is_depth),
            bool(self.project_on_slope), int(self.pressure_model), bool(self.surface_pressure),
            float(self.diffusion), float(self.bed_layer_thickness), int(self.erosion_law),
            float(self.erosion_coefficient), float(self.bed_saturation), REST_FROUDE)


def relation_code(name):
    return {"linear": LINEAR, "takahashi": TAKAHASHI}[name]


def pressure_code(name):
    return {"sph": SPH, "balanced": SPH, "paper": PAPER}[name]


def erosion_law_code(name):
    return {"shear": erosion.SHEAR, "mixing": erosion.MIXING}[name]
