"""Running the members: in-process or on a Dask ``distributed`` cluster, with retry and resume.

:func:`run_members` runs every member of a table on a base and returns one
:class:`MemberResult` each, in the table's order. The scheduler is a
:class:`distributed.LocalCluster` made for the call (the default), the address
of a running scheduler, an existing :class:`distributed.Client`, or
``"synchronous"`` (one after the other in this process, without Dask). The
base is sent to the workers once (``scatter``); each task sets numba to one
thread, runs its member (:func:`~landlab_debris.ensemble.base.run_member`)
and returns the event maps and the summary only. A member that fails (an
exception in the run, a worker lost) is run once more; if it fails again its
result holds the error and the others go on.

With a ``folder``, each finished member is written there
(``member_000007.npz``: its maps, parameters and summary, with a hash of the
base) as soon as it comes back, and a later call with the same folder reads
the members already written for the same base and parameters instead of
running them again: an interrupted ensemble resumes where it stopped.
Failed members are not written, so they are tried again.
"""

import json
import math
import os
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .base import MAPS, Base, run_member
from .members import table_members

__all__ = ["MemberResult", "run_members", "member_path"]

#: Version of the member files; a file of another version is run again.
FILE_VERSION = 1


@dataclass
class MemberResult:
    """The result of one member.

    Attributes
    ----------
    member : int
        Its number.
    parameters : dict
        Its parameters.
    maps : dict or None
        The event maps (:data:`~landlab_debris.ensemble.base.MAPS`), None if
        it failed.
    summary : dict or None
        Its figures (:func:`~landlab_debris.ensemble.base.run_member`), None
        if it failed.
    error : str or None
        Why it failed (the last line of the exception), None if it did not.
    attempts : int
        How many times it was run (0: read from a file).
    """

    member: int
    parameters: dict
    maps: dict = None
    summary: dict = None
    error: str = None
    attempts: int = 1
    traceback: str = field(default=None, repr=False)

    @property
    def ok(self):
        """Whether the member ran to the end."""
        return self.error is None


def _plain(value):
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _parameter_rows(members):
    return [(int(member), {name: _plain(value) for name, value in row.items()})
            for member, row in zip(members.index, members.to_dict("records"))]


def _task(base, member, parameters):
    """One member on a worker: numba on one thread, exceptions returned, not raised."""
    import numba

    numba.set_num_threads(1)
    return _attempt(base, member, parameters)


def _attempt(base, member, parameters):
    try:
        out = run_member(base, parameters)
    except Exception as error:  # noqa: BLE001 - reported with the member
        return MemberResult(member, parameters, error=_describe(error),
                            traceback=traceback.format_exc())
    return MemberResult(member, parameters, maps=out["maps"], summary=out["summary"])


def _describe(error):
    text = str(error).splitlines()[0] if str(error) else ""
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def member_path(folder, member):
    """The file of member ``member`` in ``folder``."""
    return Path(folder) / f"member_{int(member):06d}.npz"


def _json_value(value):
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return _plain(value)


def _write(folder, base, result):
    path = member_path(folder, result.member)
    meta = {"version": FILE_VERSION, "base": base.fingerprint, "member": result.member,
            "parameters": result.parameters, "attempts": result.attempts,
            "summary": {k: _json_value(v) for k, v in result.summary.items()}}
    temporary = path.with_name(path.stem + ".partial.npz")
    np.savez_compressed(temporary, meta=np.array(json.dumps(meta)),
                        **{f"map__{k}": v for k, v in result.maps.items()})
    os.replace(temporary, path)  # a crash mid-write leaves no half file behind


def _read(folder, base, member, parameters):
    """The member written in ``folder`` for this base and these parameters, or None."""
    path = member_path(folder, member)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            maps = {k: data[f"map__{k}"] for k in MAPS}
    except (OSError, ValueError, KeyError):
        return None  # unreadable: run it again
    if (meta.get("version") != FILE_VERSION or meta.get("base") != base.fingerprint
            or meta.get("parameters") != json.loads(json.dumps(parameters))):
        return None
    summary = {k: (float(v) if isinstance(v, str) else v) for k, v in meta["summary"].items()}
    return MemberResult(member, parameters, maps=maps, summary=summary, attempts=0)


def _open_client(scheduler, workers):
    """The client and a function that closes what was opened here."""
    from distributed import Client, LocalCluster

    if isinstance(scheduler, Client):
        return scheduler, lambda: None
    if isinstance(scheduler, str):
        client = Client(scheduler)
        return client, client.close
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    client = Client(cluster)

    def close():
        client.close()
        cluster.close()

    return client, close


def _check_scheduler(scheduler, workers):
    if scheduler is not None and scheduler != "synchronous" and not isinstance(scheduler, str):
        from distributed import Client

        if not isinstance(scheduler, Client):
            raise TypeError(f"scheduler: expected None, 'synchronous', an address or a "
                            f"distributed.Client, got {type(scheduler).__name__}")
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
        if scheduler is not None:
            raise ValueError("workers: only for the LocalCluster made when scheduler is None")


def run_members(base, members, *, scheduler=None, workers=None, folder=None, retries=1,
                stream=None):
    """Run every member of a table on a base.

    Parameters
    ----------
    base : Base
        What the members share.
    members : pandas.DataFrame or table
        From :func:`~landlab_debris.ensemble.members.sample_members`,
        :func:`~landlab_debris.ensemble.members.grid_members`, or anything
        :func:`~landlab_debris.ensemble.members.table_members` takes.
    scheduler : None, str or distributed.Client, optional
        None: a LocalCluster of ``workers`` processes of one thread, made
        and closed here; ``"synchronous"``: in this process, one member after
        the other; an address (``"tcp://host:8786"``): a running scheduler;
        a Client: used as it is (and left open).
    workers : int, optional
        Number of workers of the LocalCluster (default: one per core).
    folder : str or path-like, optional
        Write each member there as it finishes, and read those already
        written (same base, same parameters) instead of running them.
    retries : int, optional
        How many more times a failed member is run.
    stream : file-like, optional
        Where to print a line per member finished.

    Returns
    -------
    list of MemberResult
        In the order of ``members``.

    Examples
    --------
    >>> from landlab_debris.ensemble import Base, sample_members, Uniform
    >>> from landlab_debris.workflows.synthetic import landslide, valley
    >>> grid = valley((30, 12), 5.0)
    >>> _ = landslide(grid, (27.5, 110.0), 12.0, 2.0)
    >>> base = Base.from_grid(grid, duration=2.0, particle_height=1.0, relaxation_steps=30)
    >>> table = sample_members({"critical_slope": Uniform(0.15, 0.3)}, 2, seed=3)
    >>> results = run_members(base, table, scheduler="synchronous")
    >>> [r.ok for r in results]
    [True, True]
    """
    if not isinstance(base, Base):
        raise TypeError(f"base: expected an ensemble Base, got {type(base).__name__}")
    members = table_members(members)
    _check_scheduler(scheduler, workers)
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries: must be an integer >= 0, got {retries!r}")
    rows = _parameter_rows(members)
    done = {}
    if folder is not None:
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        for member, parameters in rows:
            result = _read(folder, base, member, parameters)
            if result is not None:
                done[member] = result
    todo = [(m, p) for m, p in rows if m not in done]

    def finish(result):
        done[result.member] = result
        if folder is not None and result.ok:
            _write(folder, base, result)
        if stream is not None:
            state = "ok" if result.ok else f"FAILED ({result.error})"
            print(f"  member {result.member}: {state} [{len(done)}/{len(rows)}]", file=stream,
                  flush=True)

    if todo and scheduler == "synchronous":
        for member, parameters in todo:
            for attempt in range(1, retries + 2):
                result = _attempt(base, member, parameters)
                result.attempts = attempt
                if result.ok:
                    break
            finish(result)
    elif todo:
        _run_distributed(base, todo, scheduler, workers, retries, finish)
    return [done[m] for m, _ in rows]


def _run_distributed(base, todo, scheduler, workers, retries, finish):
    from distributed import as_completed

    client, close = _open_client(scheduler, workers)
    try:
        shared = client.scatter(base, broadcast=True, hash=False)
        futures = {}

        def submit(member, parameters, attempt):
            nonlocal shared
            if shared.status != "finished":
                # every worker that held the base was lost: send it again
                shared = client.scatter(base, broadcast=True, hash=False)
            future = client.submit(_task, shared, member, parameters, pure=False,
                                   key=f"member-{base.fingerprint[:12]}-{member}-{attempt}")
            futures[future] = (member, parameters, attempt)
            return future

        queue = as_completed([submit(m, p, 1) for m, p in todo])
        for future in queue:
            member, parameters, attempt = futures.pop(future)
            try:
                result = future.result()
            except Exception as error:  # noqa: BLE001 - a worker lost, a task cancelled
                result = MemberResult(member, parameters, error=_describe(error),
                                      traceback=traceback.format_exc())
            result.attempts = attempt
            future.release()
            if not result.ok and attempt <= retries:
                queue.add(submit(member, parameters, attempt + 1))
                continue
            finish(result)
    finally:
        close()
