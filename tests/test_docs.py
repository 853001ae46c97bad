"""The documentation users get: in the project, cited where it is, with stable sections."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_AND_README = sorted((ROOT / "landlab_debris").rglob("*.py")) + [ROOT / "README.md"]
CITING = PACKAGE_AND_README + sorted((ROOT / "tests").glob("*.py")) + sorted(
    (ROOT / "docs").glob("*.md")) + sorted((ROOT / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("path", PACKAGE_AND_README, ids=lambda p: p.name)
def test_nothing_points_outside_the_project(path):
    text = path.read_text()
    assert "../shared" not in text
    assert not re.search(r"(?<![/\w])MODEL\.md", text)


def test_every_document_cited_exists():
    cited = set()
    for path in CITING:
        cited.update(re.findall(r"\bdocs/[\w.-]+\.md", path.read_text()))
    assert "docs/model.md" in cited
    for name in cited:
        assert (ROOT / name).is_file(), name
    # links between the documents
    for doc in (ROOT / "docs").glob("*.md"):
        for link in re.findall(r"\]\(([\w.-]+\.md)\)", doc.read_text()):
            assert (doc.parent / link).is_file(), f"{doc.name} -> {link}"


def test_model_chapter_keeps_its_section_numbers():
    text = (ROOT / "docs" / "model.md").read_text()
    numbers = re.findall(r"^##+ (\d+[ab]?)\. ", text, flags=re.MULTILINE)
    assert numbers == ["1", "2", "3", "4", "5", "6", "6a", "6b", "7", "8", "8a", "9", "10",
                       "11"]


def test_section_references_exist():
    text = (ROOT / "docs" / "model.md").read_text()
    sections = set(re.findall(r"^##+ (\d+[ab]?)\. ", text, flags=re.MULTILINE))
    for path in CITING:
        for number in re.findall(r"docs/model\.md,? Sections? (\d+[ab]?)", path.read_text()):
            assert number in sections, f"{path.name}: Section {number}"


def test_parameter_guide_lists_every_keyword():
    import inspect

    from landlab_debris import DebrisFlowParticles

    guide = (ROOT / "docs" / "parameters.md").read_text()
    for name, parameter in inspect.signature(DebrisFlowParticles.__init__).parameters.items():
        if parameter.kind is inspect.Parameter.KEYWORD_ONLY:
            assert f"`{name}`" in guide, name


def test_fields_table_lists_every_field():
    from landlab_debris import DebrisFlowParticles

    table = (ROOT / "docs" / "fields.md").read_text()
    for name, info in DebrisFlowParticles._info.items():
        assert f"`{name}`" in table, name


# -- the tables of docs/parameters.md and docs/fields.md against the code ---------

def _table(path, header, columns):
    """The rows of the markdown table of ``path`` whose header is ``header`` (its cells),
    as lists of their first ``columns`` cells, stripped (later cells may hold a '|')."""
    lines = (ROOT / path).read_text().splitlines()
    want = "| " + " | ".join(header) + " |"
    starts = [k for k, line in enumerate(lines) if line.startswith(want)]
    assert starts, f"{path}: no table headed {want}"
    rows = []
    for start in starts:
        for line in lines[start + 2:]:
            if not line.startswith("|"):
                break
            rows.append([cell.strip() for cell in line.strip("|").split("|", columns)[:columns]])
    return rows


def _name(cell):
    assert cell.startswith("`") and cell.endswith("`"), cell
    return cell.strip("`")


def _keywords():
    import inspect

    from landlab_debris import DebrisFlowParticles

    return {name: p.default for name, p in
            inspect.signature(DebrisFlowParticles.__init__).parameters.items()
            if p.kind is inspect.Parameter.KEYWORD_ONLY}


def _docstring_entries():
    """The component docstring's description of each keyword (numpydoc Parameters)."""
    import inspect

    from landlab_debris import DebrisFlowParticles

    doc = inspect.getdoc(DebrisFlowParticles)
    section = doc[doc.index("Parameters\n----------"):doc.index("Notes\n-----")]
    entries, names = {}, []
    for line in section.splitlines()[2:]:
        if line and not line.startswith(" "):
            names = [name.strip() for name in line.split(" : ")[0].split(",")]
            for name in names:
                entries[name] = ""
        else:
            for name in names:
                entries[name] += " " + line.strip()
    return entries


#: What a default of None means, as the guide words it, and how the code shows it
#: (on a component built with every default): a keyword given None by the
#: signature needs an entry here.
def _none_defaults(flow, grid):
    from landlab_debris.component.config import (DEFAULT_PARTICLE_HEIGHT, MIN_RELEASE_PARTICLES,
                                       PARTICLE_HEIGHT_FRACTION)

    return {
        "bed_critical_slope": ("`critical_slope`",
                               bool((flow.bed_critical_slope == flow.critical_slope).all())),
        "particle_spacing": ("the node spacing", flow.particle_spacing == grid.dx),
        "particle_height": (f"None: a quarter of the thickest release or surface water present "
                            f"at construction, but no more than makes {MIN_RELEASE_PARTICLES} "
                            f"particles of their whole volume (`volume / "
                            f"({MIN_RELEASE_PARTICLES} d0**2)`); {DEFAULT_PARTICLE_HEIGHT:g} "
                            f"if none",
                            PARTICLE_HEIGHT_FRACTION == 0.25
                            and flow.particle_height == DEFAULT_PARTICLE_HEIGHT),
        "smoothing_length": ('`"variable"`', flow.smoothing_length == "variable"),
        "runoff_handover_depth": ("None: never by its depth alone",
                                  flow.runoff_handover_depth is None),
    }


def test_parameter_table_holds_the_code_defaults_and_units():
    """Each keyword's default in docs/parameters.md is the signature's, its unit the
    docstring's: a changed default or unit, a keyword added or removed, fails here."""
    from landlab import RasterModelGrid

    from landlab_debris import DebrisFlowParticles

    rows = _table("docs/parameters.md", ["keyword", "units", "default"], 3)
    table = {_name(name): (units, default) for name, units, default in rows}
    keywords = _keywords()
    assert sorted(table) == sorted(keywords)

    grid = RasterModelGrid((5, 5), xy_spacing=2.0)
    grid.add_zeros("topographic__elevation", at="node")
    grid.add_zeros("soil__depth", at="node")
    none_means = _none_defaults(DebrisFlowParticles(grid), grid)
    entries = _docstring_entries()
    for name, default in keywords.items():
        units, documented = table[name]
        if default is None:
            assert name in none_means, f"{name}: say in _none_defaults what None means"
            text, holds = none_means[name]
            assert documented == text and holds, name
        elif isinstance(default, str):
            assert documented == f'`"{default}"`', name
        else:
            assert float(documented) == default, f"{name}: {documented} in the guide, {default}"
        if units in ("1", "—", "m/m"):
            continue  # a ratio: the docstring names none
        entry = entries[name]
        if units == "d0":
            assert "units of d0" in entry, name
        else:
            assert re.search(rf"\({re.escape(units)}[,)]", entry), f"{name}: ({units})"


def test_fields_tables_hold_the_code_units_and_intents():
    """Every field of ``_info`` in docs/fields.md with its units, intent and whether it is
    required, in the table of its direction; no field the code lacks."""
    from landlab_debris import DebrisFlowParticles

    info = DebrisFlowParticles._info
    inputs = _table("docs/fields.md", ["field", "units", "intent", "required", "vertical"], 4)
    outputs = _table("docs/fields.md", ["field", "units", "vertical"], 2)
    documented = [_name(row[0]) for row in inputs + outputs]
    assert sorted(documented) == sorted(info)
    for field, units, intent, required in inputs:
        entry = info[_name(field)]
        assert "in" in entry["intent"], field
        assert (units, intent, required) == (entry["units"], entry["intent"],
                                             "no" if entry["optional"] else "yes"), field
    for field, units in outputs:
        entry = info[_name(field)]
        assert entry["intent"] == "out", field
        # a concentration is "-" in Landlab's table and "1" (UDUNITS) in the guide
        assert units == {"-": "1"}.get(entry["units"], entry["units"]), field


def test_case_file_tables_hold_the_schema():
    """Every key of schema.SCHEMA in the case-file tables (docs/parameters.md and
    docs/case_file.md) with the schema's default; no key the schema lacks."""
    from landlab_debris.workflows import schema as case

    rows = (_table("docs/parameters.md", ["key", "kind", "default"], 3)
            + _table("docs/case_file.md", ["key", "values", "default"], 3))
    table = {_name(key): default for key, _, default in rows}
    schema = {f"{name}.{key}": spec for name, keys in case.SCHEMA.items() if keys
              for key, spec in keys.items()}
    documented = {key for key in table if not key.startswith(("<raster>", "flow.",
                                                              "ensemble.parameters.",
                                                              "calibration.parameters.",
                                                              "calibration.weights."))}
    documented |= {key.rsplit(".", 1)[0] for key in table
                   if key.endswith(".<name>") or key.endswith(".<part>")}
    assert sorted(documented) == sorted(schema)
    assert "flow.<keyword>" in table
    for key, (kind, default) in schema.items():
        text = table.get(key) or table.get(key + ".<name>") or table.get(key + ".<part>")
        if key == "run.interval":
            default = case.DEFAULT_INTERVAL  # None in the schema: the run's own
        if default is case._REQUIRED:
            assert text == "required", key
        elif isinstance(default, bool):
            assert text == str(default).lower(), key
        elif isinstance(default, str):
            assert text == f'`"{default}"`', key
        elif isinstance(default, list):
            assert [float(v) for v in text.strip("`[]").split(",")] == default, key
        elif default is not None:
            assert float(text) == default, key


# -- the README and the figures of the docs -----------------------------------------

README = (ROOT / "README.md").read_text()
FIGURE_DOCS = [ROOT / "README.md", ROOT / "docs" / "validation.md",
               ROOT / "docs" / "performance.md"]


def test_readme_is_short_and_says_first_what_this_is():
    assert len(README.splitlines()) <= 250
    first = README.split("\n\n")[1]
    assert "Landlab" in first and "component" in first and "debris flow" in first


def test_readme_gives_the_command_ci_runs_and_a_demo_the_cli_has():
    from landlab_debris.workflows.cli import _parser

    commands = re.search(r"```bash\n(.*?)```", README, flags=re.S).group(1).splitlines()
    commands = [line.split("#")[0].strip() for line in commands]
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert commands[1] == ci
    setup, run = commands[0].split(" && ")
    assert setup == "bash scripts/make-venv" and run.startswith(".venv/bin/landlab-debris ")
    _parser().parse_args(run.split()[1:])  # the CLI takes it (SystemExit if not)


@pytest.mark.parametrize("path", [ROOT / "README.md", ROOT / "CHANGELOG.md"]
                         + sorted((ROOT / "docs").glob("*.md")), ids=lambda p: p.name)
def test_every_test_and_benchmark_the_docs_name_exists(path):
    text = path.read_text()
    for script in re.findall(r"\b(?:benchmarks/)?(bench_\w+|compare_\w+)\.py", text):
        if script == "bench_x":
            continue  # "run a benchmark with ..."
        assert (ROOT / "benchmarks" / f"{script}.py").is_file(), script
    for module, name in re.findall(r"\btests/(test_\w+)\.py(?:::(test_\w+))?", text):
        if module == "test_x":
            continue  # "run a test with ..."
        source = (ROOT / "tests" / f"{module}.py").read_text()
        assert not name or f"def {name}(" in source, f"{module}::{name}"


def _tables(path):
    """The markdown tables of ``path``: (header cells, rows as lines), in order."""
    lines = path.read_text().splitlines() + [""]
    tables, k = [], 0
    while k < len(lines) - 1:
        if lines[k].startswith("|") and re.fullmatch(r"[|\- ]+", lines[k + 1]):
            header = [cell.strip() for cell in lines[k].strip("|").split("|")]
            rows, k = [], k + 2
            while lines[k].startswith("|"):
                rows.append(lines[k])
                k += 1
            tables.append((header, rows))
        k += 1
    return tables


@pytest.mark.parametrize("path", FIGURE_DOCS, ids=lambda p: p.name)
def test_every_row_of_figures_names_its_source(path):
    """A row of a table of figures names the test, benchmark or command that gives it;
    where the table has a date column, the date is a day (the demo's table is dated
    above it)."""
    tables = [(header, rows) for header, rows in _tables(path)
              if "reproduce with" in header or "held by" in header]
    assert tables
    for header, rows in tables:
        for line in rows:
            assert re.search(r"tests/|benchmarks/|bench_|compare_|landlab-debris |physics test",
                             line), f"{path.name}: {line[:80]}"
            if header[-1] == "date":
                assert re.search(r"\| \d{1,2}(-\d{1,2})? Dec 2026[^|]*\|$", line), \
                    f"{path.name}: {line[:80]}"


def test_the_readme_quick_start_runs_and_conserves(capsys):
    """The quick start as a user pastes it: the slide moves and the budget closes."""
    code = re.search(r"```python\n(.*?)```", README, flags=re.S).group(1)
    scope = {}
    exec(compile(code, "README.md", "exec"), scope)
    flow, grid = scope["flow"], scope["grid"]
    assert float(capsys.readouterr().out) < 1e-12
    assert flow.budget.soil.deposited > 0.0 or flow.number_of_particles > 0
    assert grid.at_node["debris_flow__max_flow_depth"].max() > 0.1
