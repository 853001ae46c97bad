"""The package's layout: one folder per layer, imports only going down, no cycle.

The layers, top to bottom (docs/development.md, "Layout"): the package root,
``workflows/``, ``ensemble/``, ``io/``, ``component/`` (the component and its
state), ``grid/`` (the exchange between the Landlab grid and the particles),
``solver/`` (the model over plain arrays) and ``physics/`` (the numba
kernels). A module may import its own layer and the
layers below it; the module graph, lazy imports included, has no cycle.
"""

import ast
import importlib
import pathlib
import warnings

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "landlab_debris"

#: Rank of each layer: a module imports modules of its rank or lower.
LAYERS = {"physics": 0, "solver": 1, "grid": 2, "component": 3, "io": 4, "ensemble": 5,
          "workflows": 6}
#: The package root's own modules, above every layer.
ROOT = {"__init__", "__main__", "_moved"}
#: Below every layer: read by any module.
BOTTOM = {"_version"}


def module_name(path):
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def rank(name):
    parts = name.split(".")
    if name in BOTTOM:
        return -1
    if name in ROOT or name == "":
        return 99
    return LAYERS[parts[0]]


def imports_of(path, source=None):
    """The package modules a file imports, wherever the import stands (lazy ones too)."""
    package = list(path.relative_to(PACKAGE).parent.parts)
    found = set()
    for node in ast.walk(ast.parse(path.read_text() if source is None else source)):
        if isinstance(node, ast.Import):
            found.update(a.name[len("landlab_debris."):] for a in node.names
                         if a.name.startswith("landlab_debris."))
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            if node.module and node.module.startswith("landlab_debris."):
                found.add(node.module[len("landlab_debris."):])
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - (node.level - 1)]
            if node.module:
                found.add(".".join(base + [node.module]))
            else:  # from . import x: x is a module or a name of the package
                for alias in node.names:
                    candidate = ".".join(base + [alias.name])
                    found.add(candidate if _is_module(candidate) else ".".join(base))
    return found


def _is_module(name):
    path = PACKAGE.joinpath(*name.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def graph():
    edges = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        edges[module_name(path)] = imports_of(path)
    return edges


def upward_imports(edges):
    return [f"{module} (layer {rank(module)}) imports {target} (layer {rank(target)})"
            for module, targets in edges.items() for target in targets
            if rank(target) > rank(module)]


def cycles_of(edges):
    state, cycles = {}, []

    def visit(node, trail):
        state[node] = "open"
        for target in sorted(edges.get(node, ())):
            if target not in edges or target == node:
                continue
            if state.get(target) == "open":
                cycles.append(" -> ".join(trail[trail.index(target):] + [target]))
            elif target not in state:
                visit(target, trail + [target])
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node, [node])
    return cycles


def test_every_module_is_in_a_layer():
    """The package root holds only the package's own modules: the rest is in layers."""
    loose = [name for name in graph() if name not in ROOT | BOTTOM and name != ""
             and name.split(".")[0] not in LAYERS]
    assert loose == []


def test_imports_only_go_down_the_layers():
    assert upward_imports(graph()) == []


def test_the_module_graph_has_no_cycle():
    assert cycles_of(graph()) == []


def test_the_checks_catch_an_upward_import_and_a_cycle():
    """Each check can fail: a kernel importing the particle set, and the cycle of 0.1."""
    edges = graph()
    kernel = PACKAGE / "physics" / "sph.py"
    edges["physics.sph"] = edges["physics.sph"] | imports_of(
        kernel, "from ..solver.particles import X\n")
    assert upward_imports(edges) == [
        "physics.sph (layer 0) imports solver.particles (layer 1)"]
    edges = graph()
    edges["workflows.schema"] = edges["workflows.schema"] | {"workflows.case"}
    assert cycles_of(edges)


@pytest.mark.parametrize("old, new, name", [
    ("landlab_debris.synthetic", "landlab_debris.workflows.synthetic", "valley"),
    ("landlab_debris.case", "landlab_debris.workflows.case", "load_case"),
    ("landlab_debris.workflow", "landlab_debris.workflows.two_step", "two_step_event"),
    ("landlab_debris.summary", "landlab_debris.io.summary", "runout_length"),
    ("landlab_debris.plot", "landlab_debris.io.plot", "plot_maps"),
    ("landlab_debris.georaster", "landlab_debris.io.rasters", "read_raster"),
    ("landlab_debris.cli", "landlab_debris.workflows.cli", "main"),
])
def test_the_modules_names_of_0_1_still_import(old, new, name):
    """Scripts written for the flat package keep working, told of the move."""
    import sys

    sys.modules.pop(old, None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    assert getattr(module, name) is getattr(importlib.import_module(new), name)
    assert any(issubclass(w.category, DeprecationWarning) and new in str(w.message)
               for w in caught)


def test_the_netcdf_functions_are_where_they_were():
    from landlab_debris import io
    from landlab_debris.io import netcdf

    assert io.write_netcdf is netcdf.write_netcdf
    assert io.run_and_record is netcdf.run_and_record


#: The house rules (issue 25): a module a reader can hold, a function a reader
#: can follow, a kernel whose signature says what it touches.
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80  # of code: the docstring (with its examples) apart
MAX_KERNEL_ARGUMENTS = 10


def _is_kernel(node):
    for decorator in node.decorator_list:
        target = decorator.func if isinstance(decorator, ast.Call) else decorator
        name = getattr(target, "id", getattr(target, "attr", ""))
        if name == "njit" or (name == "jit" and isinstance(decorator, ast.Call)):
            return True
    return False


def _functions():
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                yield path, node


def code_lines(node):
    """Lines of a function from its first statement after the docstring to its end."""
    body = node.body
    first = body[0]
    if (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
            and isinstance(first.value.value, str) and len(body) > 1):
        first = body[1]
    return node.end_lineno - first.lineno + 1


def test_no_module_is_longer_than_the_limit():
    long = {str(path.relative_to(PACKAGE)): n for path in sorted(PACKAGE.rglob("*.py"))
            if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES}
    assert long == {}


def test_no_function_is_longer_than_the_limit():
    long = [f"{path.relative_to(PACKAGE)}:{node.lineno} {node.name} ({code_lines(node)})"
            for path, node in _functions() if code_lines(node) > MAX_FUNCTION_LINES]
    assert long == []


def test_every_kernel_is_in_physics_and_takes_few_arguments():
    outside = [f"{path.relative_to(PACKAGE)}:{node.name}" for path, node in _functions()
               if _is_kernel(node) and path.parent.name != "physics"]
    wide = [f"{path.relative_to(PACKAGE)}:{node.name} ({len(node.args.args)})"
            for path, node in _functions()
            if _is_kernel(node) and len(node.args.args) > MAX_KERNEL_ARGUMENTS]
    assert (outside, wide) == ([], [])
