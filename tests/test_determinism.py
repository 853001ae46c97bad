"""The same inputs give bitwise the same outputs, run after run and on 1 or 2 threads (issue 9)."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

CASE = textwrap.dedent("""
    import sys
    import numpy as np
    from landlab_debris import DebrisFlowParticles
    from landlab_debris.workflows.synthetic import landslide, valley

    def run():
        grid = valley((24, 10), 5.0)
        landslide(grid, (25.0, 95.0), 10.0, 1.5)
        flow = DebrisFlowParticles(grid, critical_slope=0.25, rainfall_intensity=3000.0,
                                   rain_particle_depth=0.002, relaxation_steps=100, seed=7)
        for _ in range(3):
            flow.run_one_step(1.5)
        out = {"field__" + name: grid.at_node[name] for name in DebrisFlowParticles._info
               if name in grid.at_node}
        out.update({"particle__" + key: value for key, value in flow.particles.items()})
        out["substeps"] = np.array([flow.number_of_substeps])
        return out

    if __name__ == "__main__":
        import numba
        out = run()
        out["threads"] = np.array([numba.get_num_threads()])
        np.savez(sys.argv[1], **out)
""")


def _run(tmp_path, threads):
    script = tmp_path / "case.py"
    script.write_text(CASE)
    target = tmp_path / f"out{threads}.npz"
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads),
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    subprocess.run([sys.executable, str(script), str(target)], check=True, env=env,
                   cwd=tmp_path, timeout=300)
    with np.load(target) as data:
        return {key: data[key] for key in data.files}


def _assert_bitwise(a, b):
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].tobytes() == b[key].tobytes(), key


def test_one_and_two_threads_are_bitwise_equal(tmp_path):
    one = _run(tmp_path, 1)
    two = _run(tmp_path, 2)
    assert one.pop("threads")[0] == 1 and two.pop("threads")[0] == 2
    assert one["particle__x"].size > 0
    assert np.nanmax(one["field__debris_flow__max_flow_depth"]) > 0.0
    _assert_bitwise(one, two)


def test_run_after_run_is_bitwise_equal():
    namespace = {}
    exec(compile(CASE, "case", "exec"), namespace)
    _assert_bitwise(namespace["run"](), namespace["run"]())


STAMPED = textwrap.dedent("""
    import os
    from landlab_debris.physics.kernel_cache import stamp_caches_by_package

    if os.environ.get("STAMP") == "1":
        stamp_caches_by_package(os.path.dirname(__file__))
""")
CALLER = textwrap.dedent("""
    from numba import njit

    from .callee import rate


    @njit(cache=True)
    def twice_the_rate():
        return 2.0 * rate()
""")


def _twice_the_rate(tmp_path, stamp):
    """What a cached kernel of a two-module package returns, in a new process."""
    env = dict(os.environ, STAMP=str(int(stamp)),
               PYTHONPATH=os.pathsep.join([str(tmp_path), str(ROOT),
                                           os.environ.get("PYTHONPATH", "")]))
    env.pop("NUMBA_CACHE_DIR", None)  # the cache beside the sources, as in a checkout
    out = subprocess.run([sys.executable, "-c", "from kernels.caller import twice_the_rate; "
                          "print(twice_the_rate())"], check=True, env=env, cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    return float(out.stdout.split()[-1])


def _write_kernels(tmp_path, rate):
    package = tmp_path / "kernels"
    package.mkdir(exist_ok=True)
    (package / "__init__.py").write_text(STAMPED)
    (package / "caller.py").write_text(CALLER)
    (package / "callee.py").write_text(
        f"from numba import njit\n\n\n@njit(cache=True)\ndef rate():\n    return {rate}\n")


def test_a_cached_kernel_follows_an_edit_of_the_module_it_calls(tmp_path):
    """After an edit to a callee's module, its caller's cached code is not used (issue 23).

    numba alone keys a kernel's cache on its own file, so the caller kept
    the callee's old code: the same sources gave 11.1 and 11.9 on hugo_site,
    by the history of the cache (physics/kernel_cache.py). Here the callee's
    rate goes from 1 to 3 while the caller's file stays as it was; the
    package stamp of :func:`.kernel_cache.stamp_caches_by_package` (which
    physics/__init__.py sets for the model's kernels) must recompile the
    caller. Without it this gives 2.0 twice (measured, numba 0.68).
    """
    _write_kernels(tmp_path, 1.0)
    assert _twice_the_rate(tmp_path, stamp=True) == 2.0
    assert _twice_the_rate(tmp_path, stamp=True) == 2.0  # from the cache
    _write_kernels(tmp_path, 3.0)
    assert _twice_the_rate(tmp_path, stamp=True) == 6.0


def test_every_kernel_of_the_model_is_cached_under_the_package_stamp():
    """Each cached numba kernel of physics/ is stamped by the whole package's sources."""
    import importlib
    import pkgutil

    from numba.core.registry import CPUDispatcher

    import landlab_debris.physics as physics
    from landlab_debris.physics.kernel_cache import package_stamp

    stamp = ("package", package_stamp(Path(physics.__file__).parent))
    kernels = 0
    for module in pkgutil.iter_modules(physics.__path__):
        for value in vars(importlib.import_module(f"{physics.__name__}.{module.name}")).values():
            if isinstance(value, CPUDispatcher) and value._cache is not None and \
                    getattr(value._cache, "_cache_file", None) is not None:
                kernels += 1
                assert value._cache._cache_file._source_stamp == stamp, value
    assert kernels > 40
