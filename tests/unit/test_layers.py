"""The package's stages import only the stages below them (every import, lazy ones included)."""

import ast
from pathlib import Path

import afofc_drake

PACKAGE = Path(afofc_drake.__file__).parent
# Bottom to top; a module may import its own stage and any stage listed before it. As in Drake's hardware_sim,
# each part's config sits beside its builder (systems, diagrams) and the scenario composes them from above;
# the loop is assembled from a scenario.
STAGES = ["validation", "laws", "models", "systems", "diagrams", "scenario", "loop", "simulation", "hardware",
          "results", "pages", "studies", "cli"]


def _stage(module: str) -> str:
    return module.split(".")[1] if module.count(".") else "__init__"


def _imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("afofc_drake."):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("afofc_drake."))
    return found


def test_every_module_imports_only_its_own_stage_and_those_below():
    violations = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = ".".join(("afofc_drake", *path.relative_to(PACKAGE).with_suffix("").parts))
        own = _stage(module)
        if own == "__init__":
            continue
        for imported in _imports(path):
            other = _stage(imported)
            if STAGES.index(other) > STAGES.index(own):
                violations.append(f"{module} ({own}) imports {imported} ({other})")
    assert not violations, "stages reach upwards:\n" + "\n".join(violations)


def test_the_check_sees_a_violation(tmp_path):
    """The walker finds a lazy import inside a function, so the test above can fail."""
    sample = tmp_path / "sample.py"
    sample.write_text("def f():\n    from afofc_drake.pages.report import page\n")
    assert _imports(sample) == {"afofc_drake.pages.report"}
    assert STAGES.index(_stage("afofc_drake.pages.report")) > STAGES.index(_stage("afofc_drake.simulation.run"))


def test_every_package_folder_is_a_regular_package():
    """A folder without __init__.py would be left out of a non-editable install (data folders: package-data)."""
    missing = [str(d.relative_to(PACKAGE)) for d in PACKAGE.rglob("*")
               if d.is_dir() and d.name not in ("__pycache__", "presets", "specs")
               and not (d / "__init__.py").is_file()]
    assert not missing, missing


def _module_graph() -> dict[str, set[str]]:
    modules = {".".join(("afofc_drake", *p.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(".__init__"): p
               for p in PACKAGE.rglob("*.py")}
    return {name: {m for m in _imports(path) if m in modules} for name, path in modules.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    found, state = [], {}

    def visit(node, path):
        state[node] = "open"
        for other in sorted(graph.get(node, ())):
            if state.get(other) == "open":
                found.append(path[path.index(other):] + [other])
            elif other not in state:
                visit(other, path + [other])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])
    return found


def test_no_module_imports_itself_back_through_others():
    """No circle between modules (lazy imports included): e.g. models.robots and models.urdf_arm once did."""
    cycles = _cycles(_module_graph())
    assert not cycles, "import circles:\n" + "\n".join(" -> ".join(c) for c in cycles)


def test_the_circle_check_sees_a_circle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]


MAX_LINES = 400  # a module longer than this holds more than one concern: split it by concern


def test_no_module_is_longer_than_one_concern_needs():
    long = {str(p.relative_to(PACKAGE)): n for p in PACKAGE.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"
