"""Every notebook runs from top to bottom, quickly, and is stored without outputs."""

import os
import tempfile
import time
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

#: Longest wall time (s) a notebook may take: they must stay small enough for CI.
TIME_LIMIT = 120.0


def test_there_are_notebooks():
    names = {path.name for path in NOTEBOOKS}
    assert {"debris_flow_runout.ipynb", "own_dem_case_file.ipynb", "landscape_coupling.ipynb",
            "entrainment.ipynb", "real_landslide_sthelens.ipynb",
            "two_step_rainfall.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_stored_without_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_needs_nothing_outside_the_project(path):
    """A fresh clone runs every cell: the data come from examples/, nothing is skipped."""
    text = path.read_text()
    assert "shared/data" not in text and "HAVE_DATA" not in text
    for folder in ("examples/sthelens", "examples/hugo_site"):
        if folder.split("/")[1] in text:
            assert (ROOT / folder).is_dir()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_ends_with_a_figure(path):
    """The last code cell draws a figure (a teacher's last slide)."""
    notebook = nbformat.read(path, as_version=4)
    last = [cell for cell in notebook.cells if cell.cell_type == "code"][-1].source
    assert any(call in last for call in ("plt.", "plot_", "fig", ".plot(")), path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs(path, monkeypatch):
    # the kernel imports the package of this checkout, not another installed copy
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(path.parent)}})
    temporary = set(Path(tempfile.gettempdir()).glob("landlab_debris_case_*"))
    start = time.perf_counter()
    client.execute()  # raises CellExecutionError on the first failing cell
    elapsed = time.perf_counter() - start
    left = set(Path(tempfile.gettempdir()).glob("landlab_debris_case_*")) - temporary
    assert left == set(), f"{path.name} left {sorted(map(str, left))}"
    errors = [out for cell in notebook.cells if cell.cell_type == "code"
              for out in cell.outputs if out.get("output_type") == "error"]
    assert errors == []
    assert elapsed < TIME_LIMIT, f"{path.name} took {elapsed:.0f} s"
