"""The component's own part of the saved state: its parameters, counters, clock and rng.

:meth:`SnapshotMixIn.save_state` gathers the state of the whole run, the
solver's, the bed's and the rain's included (each part saves its own), and
:meth:`SnapshotMixIn.restore_state` gives each part its own back, every entry
checked before any is kept. :mod:`.state` lays this out in NetCDF.
"""

import inspect
from operator import attrgetter

import numpy as np

from ..grid.validate import require_state


class SnapshotMixIn:
    """:meth:`save_state` and :meth:`restore_state` of :class:`.DebrisFlowParticles`."""

    #: Float counters of the component: time, event start and the budget's inputs.
    STATE_COUNTERS = ("time", "event_start", "initial_bed_soil", "initial_bed_water",
                      "added_water", "external_soil", "external_water", "released_soil",
                      "released_water", "removed_water")
    #: Counters a state saved before they were kept may lack, and their value then.
    _NEWER_COUNTERS = {"removed_water": 0.0}
    #: Keyword arguments with no public property of their own name.
    _PARAMETER_GETTERS = {
        "kernel_support": attrgetter("_physics.kernel_support"),
        "yield_exponent": attrgetter("_physics.yield_exponent"),
        "settle_time": attrgetter("_physics.settle_time"),
        "relaxation_steps": attrgetter("_relaxation_steps"),
        "seed_jitter": attrgetter("_jitter"),
    }

    def save_state(self):
        """The whole state of the run, as a dict of arrays, numbers and dicts.

        ``parameters`` holds the keyword arguments that rebuild this component
        (as checked and normalised: per-node ones as node arrays; ``seed`` is
        left out, the generator's own state is kept); ``counters``
        (:attr:`STATE_COUNTERS`), ``clock`` and ``rng`` (the bit generator's
        state dict) are the component's; ``solver``, ``bed`` and ``rain`` are
        what :meth:`.ParticleSolver.save_state`, :meth:`.Bed.save_state` and
        :meth:`.Rain.save_state` give. The grid's fields are not part of it.
        :meth:`restore_state` takes it back.
        """
        parameters = {}
        for name, parameter in inspect.signature(type(self).__init__).parameters.items():
            if parameter.kind is not inspect.Parameter.KEYWORD_ONLY or name == "seed":
                continue
            get = self._PARAMETER_GETTERS.get(name, attrgetter(name))
            value = get(self)
            parameters[name] = np.array(value) if isinstance(value, np.ndarray) else value
        return {
            "parameters": parameters,
            "counters": {name: float(getattr(self, "_" + name)) for name in self.STATE_COUNTERS},
            "clock": self._clock.copy(),
            "rng": self._rng.bit_generator.state,
            "solver": self._solver.save_state(),
            "bed": self._bed.save_state(),
            "rain": self._rain.save_state(),
        }

    def restore_state(self, state):
        """Resume from a dict of :meth:`save_state` (of a component built with its
        ``parameters`` on a grid holding the saved fields).

        Everything is checked before it is kept: on ``ValueError`` or
        ``TypeError`` the component is as it was. The parameters are the
        constructor's and are not read here.
        """
        if not hasattr(state, "keys"):
            raise TypeError(f"state: expected a mapping, got {type(state).__name__}")
        for part in ("counters", "clock", "rng", "solver", "bed", "rain"):
            if part not in state:
                raise ValueError(f"component state: {part} is missing")
        counters = require_state({**self._NEWER_COUNTERS, **state["counters"]}, "component",
                                 numbers={name: float for name in self.STATE_COUNTERS})
        clock = require_state(state, "component", {"clock": self._clock.shape})["clock"]
        rng = random_generator(state["rng"])
        parts = {"solver": self._solver, "bed": self._bed, "rain": self._rain}
        before = {part: owner.save_state() for part, owner in parts.items()}
        try:
            for part, owner in parts.items():
                owner.restore_state(state[part])
        except (TypeError, ValueError):
            for part, owner in parts.items():  # put back those already restored
                owner.restore_state(before[part])
            raise
        for name, value in counters.items():
            setattr(self, "_" + name, value)
        self._clock[:] = clock
        self._rng = rng


#: Bit generators a saved state may name (no other name is looked up).
_BIT_GENERATORS = {"PCG64": np.random.PCG64, "PCG64DXSM": np.random.PCG64DXSM,
                   "Philox": np.random.Philox, "SFC64": np.random.SFC64,
                   "MT19937": np.random.MT19937}


def random_generator(state):
    """A numpy Generator from its bit generator's ``state`` dict (``bit_generator.state``).

    Only numpy's own bit generators are accepted; anything else is a
    ``ValueError``.

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> again = random_generator(rng.bit_generator.state)
    >>> again.random() == rng.random()
    True
    """
    try:
        bit_generator = _BIT_GENERATORS[state["bit_generator"]]()
        bit_generator.state = state
    except (TypeError, KeyError, ValueError) as error:
        raise ValueError(f"rng state: not a numpy bit generator state ({error!r})") from None
    return np.random.Generator(bit_generator)
