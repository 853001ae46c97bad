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
