"""Every input check, run before anything is written.

Each function raises ``TypeError`` or ``ValueError`` with the name of the
offending parameter or field, so that a user learns what to fix and no grid
field is half-written.
"""

import math

import numpy as np
from landlab import NodeStatus, RasterModelGrid

from ..solver.checks import require_choice, require_number, require_state  # noqa: F401
from .fields import LOOSE, RELEASE, WATER


def require_raster(grid):
    """The grid must be a RasterModelGrid with square cells."""
    if not isinstance(grid, RasterModelGrid):
        raise TypeError(
            f"grid: DebrisFlowParticles needs a RasterModelGrid, not {type(grid).__name__}"
        )
    if not math.isclose(grid.dx, grid.dy, rel_tol=1e-12):
        raise ValueError(f"grid: cells must be square (dx = {grid.dx}, dy = {grid.dy})")






def node_parameter(name, value, grid, low, low_open=False):
    """A scalar or an array of one value per node, every value finite and >= low.

    Returns a float array of one value per node.
    """
    if isinstance(value, str):
        if value not in grid.at_node:
            raise ValueError(f"{name}: no node field named {value!r}")
        value = grid.at_node[value]
    if np.ndim(value) == 0:
        scalar = require_number(name, value, low=low, low_open=low_open)
        return np.full(grid.number_of_nodes, scalar)
    array = np.asarray(value, dtype=float)
    if array.shape != (grid.number_of_nodes,):
        raise ValueError(
            f"{name}: expected a scalar or one value per node "
            f"({grid.number_of_nodes}), got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)):
        raise BadNodes(f"{name}: contains NaN or infinite values "
                       f"({first_bad(~np.isfinite(array), array)})", name,
                       _bad_nodes(~np.isfinite(array)))
    bad = array <= low if low_open else array < low
    if np.any(bad):
        bound = ">" if low_open else ">="
        raise BadNodes(f"{name}: every value must be {bound} {low} ({first_bad(bad, array)})",
                       name, _bad_nodes(bad))
    return array.copy()


class BadNodes(ValueError):
    """A ValueError about some nodes of a field, which it keeps for callers' messages.

    ``str(error)`` is the message (it names the first node); ``error.field``
    is the field or parameter and ``error.nodes`` the ids of every offending
    node, so that the case file can say how many there are without checking
    again.

    Examples
    --------
    >>> import numpy as np
    >>> error = BadNodes("soil__depth: must not be negative (node 7: -0.5)", "soil__depth",
    ...                  np.array([7, 9]))
    >>> isinstance(error, ValueError), error.field, error.nodes.tolist()
    (True, 'soil__depth', [7, 9])
    """

    def __init__(self, message, field, nodes):
        super().__init__(message)
        self.field = field
        self.nodes = np.asarray(nodes, dtype=np.int64)

    def __reduce__(self):  # picklable, for Dask workers
        return (type(self), (str(self), self.field, self.nodes))


def _bad_nodes(bad, nodes=None):
    """Node ids of the True entries of ``bad`` (aligned with ``nodes``, or with the nodes)."""
    k = np.flatnonzero(bad)
    return k if nodes is None else np.asarray(nodes)[k]


def first_bad(bad, values, nodes=None):
    """``"node N: value"`` for the first True of ``bad``.

    ``bad`` and ``values`` are aligned with ``nodes`` (node ids), or with the
    nodes themselves when ``nodes`` is None.

    Examples
    --------
    >>> import numpy as np
    >>> first_bad(np.array([False, True, True]), np.array([1.0, -0.5, -2.0]), np.array([4, 7, 9]))
    'node 7: -0.5'
    """
    k = int(np.flatnonzero(bad)[0])
    node = k if nodes is None else int(nodes[k])
    return f"node {node}: {float(values[k])!r}"


def _node_ids(grid, where):
    """Node ids of a boolean mask over the nodes, or of an array of ids."""
    where = np.asarray(where)
    if where.dtype == bool:
        return np.flatnonzero(where)
    return where


def require_field_values(grid, name, active, *, nonnegative=True):
    """A node field must be finite (and >= 0) at the active nodes.

    The message names the first offending node and its value.
    """
    values = grid.at_node[name]
    if values.dtype.kind != "f":
        raise TypeError(f"{name}: must be a float field, got dtype {values.dtype}")
    nodes = _node_ids(grid, active)
    sub = values[nodes]
    finite = np.isfinite(sub)
    if not np.all(finite):
        raise BadNodes(f"{name}: contains NaN or infinite values at open nodes "
                       f"({first_bad(~finite, sub, nodes)})", name, _bad_nodes(~finite, nodes))
    if nonnegative and np.any(sub < 0.0):
        raise BadNodes(f"{name}: must not be negative ({first_bad(sub < 0.0, sub, nodes)})",
                       name, _bad_nodes(sub < 0.0, nodes))


def require_zero_off_core(grid, name):
    """A source field must hold nothing on a boundary (non-core) node.

    Only core nodes release or take water; a positive value on a boundary
    node would otherwise be left in the field, silently unused.
    """
    values = grid.at_node[name]
    boundary = grid.boundary_nodes
    sub = values[boundary]
    bad = sub > 0.0
    if np.any(bad):
        raise BadNodes(f"{name}: must be zero on boundary nodes, only core nodes take it "
                       f"({first_bad(bad, sub, boundary)})", name, _bad_nodes(bad, boundary))


def active_nodes(grid):
    """Mask of the nodes that are not closed: those whose fields the flow reads."""
    return grid.status_at_node != NodeStatus.CLOSED


def require_supported_boundaries(grid):
    """Open and closed boundaries only: the walls and outlets know no looped ones."""
    if np.any(grid.status_at_node == NodeStatus.LOOPED):
        raise ValueError("status_at_node: looped boundaries are not supported")


def require_bed(grid):
    """The bed surface must be finite, and ``soil__depth`` finite and >= 0, off the walls."""
    active = active_nodes(grid)
    for name in ("topographic__elevation", "soil__depth"):
        require_field_values(grid, name, active,
                             nonnegative=name == "soil__depth")


def require_source(grid, name):
    """A source field (release, water, rain, loose deposit) the component can take.

    Finite and >= 0 at the core nodes; release and water zero off them; the
    loose deposit and the release no thicker than ``soil__depth``.
    """
    require_field_values(grid, name, grid.core_nodes)
    if name in (RELEASE, WATER):
        require_zero_off_core(grid, name)
    if name == LOOSE:
        active = np.flatnonzero(active_nodes(grid))
        excess = grid.at_node[LOOSE][active] - grid.at_node["soil__depth"][active]
        if np.any(excess > 1e-9):
            raise BadNodes(
                f"{LOOSE}: exceeds soil__depth at {int(np.sum(excess > 1e-9))} node(s) "
                f"({first_bad(excess > 1e-9, grid.at_node[LOOSE][active], active)})",
                LOOSE, _bad_nodes(excess > 1e-9, active))
    if name == RELEASE:
        core = grid.core_nodes
        excess = grid.at_node[RELEASE][core] - grid.at_node["soil__depth"][core]
        if np.any(excess > 0.0):
            raise BadNodes(
                f"{RELEASE}: exceeds soil__depth at {int(np.sum(excess > 0))} node(s) "
                f"({first_bad(excess > 0.0, grid.at_node[RELEASE][core], core)})",
                RELEASE, _bad_nodes(excess > 0.0, core))

