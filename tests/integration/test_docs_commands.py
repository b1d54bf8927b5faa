"""The docs hold to the code: every ``afofc ...`` command of the README and docs/**/*.md (and of the command.txt
files under docs/results/, which the pages' tables show) passes ``--check`` (or parses, for a command without one),
every ``--set`` key names a scenario field, every spec example loads and expands, and every scenario, best.yaml and
tune spec under docs/results/ loads."""

import re
import shlex
from pathlib import Path

import pytest

from afofc_drake.cli import build_parser, main

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
# The command that made each result folder: the arms, tasks, tune and sweep tables print it.
COMMAND_FILES = sorted((ROOT / "docs" / "results").rglob("command.txt"))
WITH_CHECK = ("run", "sweep", "tune", "compare")
# A synopsis, not a command: a placeholder (SPEC, F, FOLDER, ...), an optional part ([...]) or an ellipsis.
PLACEHOLDER = re.compile(r"\[|\.\.\.|(?<![\w.=-])(?:[A-Z][A-Z_0-9]*|F)(?![\w.])")
INLINE = re.compile(r"`([^`]*\bafofc [^`]*)`")  # a code span may run over a line break
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.DOTALL | re.MULTILINE)


def _commands() -> list[tuple[str, str]]:
    """(where, command text from ``afofc`` on) for every command of the pages, once each."""
    found = {}
    for page in PAGES:
        text = page.read_text()
        blocks = FENCE.findall(text)
        # A command continued over lines (a trailing backslash) is one command.
        candidates = [" ".join(span.split()) for span in INLINE.findall(FENCE.sub("", text))] + [
            line for block in blocks for line in block.replace("\\\n", " ").splitlines()]
        for candidate in candidates:
            match = re.search(r"(?:^|[\s/])(afofc (?:[a-z-]+|--help).*)", candidate)
            if match:
                command = match.group(1).split("&&")[0].split(" # ")[0].strip()
                found.setdefault(command, f"{page.name}: {command}")
    for file in COMMAND_FILES:
        command = file.read_text().strip()
        if command.startswith("afofc "):  # not the example scripts' own (python examples/task_space.py)
            found.setdefault(command, f"{file.relative_to(ROOT)}: {command}")
    return sorted((where, command) for command, where in found.items())


COMMANDS = _commands()


def _options(subcommand: str) -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[subcommand]
    return {option for action in sub._actions for option in action.option_strings}


def _required(subcommand: str) -> list[list[str]]:
    """The option strings of each option ``subcommand`` requires (``--out`` for a run, a study, the arm)."""
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[subcommand]
    return [action.option_strings for action in sub._actions if action.required and action.option_strings]


@pytest.mark.parametrize("where, command", COMMANDS, ids=[c for _, c in COMMANDS])
def test_every_documented_command_checks(where, command, monkeypatch, tmp_path, capsys):
    monkeypatch.chdir(ROOT)  # the docs' paths (specs/, examples/) are the repository's
    words = shlex.split(command)[1:]
    subcommand = words[0]
    if subcommand == "--help":
        with pytest.raises(SystemExit) as stop:
            main(["--help"])
        assert stop.value.code == 0
        return
    known = _options(subcommand)  # a KeyError here: no such subcommand
    unknown = [w.split("=")[0] for w in words if w.startswith("--") and w.split("=")[0] not in known]
    assert not unknown, f"{where}: {subcommand} has no option {unknown}"
    # The folder a command writes is the reader's to choose: --out F runs as --out TMP.
    out = [i + 1 for i, w in enumerate(words) if w == "--out" and i + 1 < len(words)]
    words = [str(tmp_path / "out") if i in out else w for i, w in enumerate(words)]
    given = [w for i, w in enumerate(words[1:], 1) if not w.startswith("--") and not words[i - 1].startswith("--")]
    mention = (subcommand in ("run", "sweep", "tune", "arm", "control") and not given) or (len(words) == 1 and subcommand != "list")
    if mention:
        return  # a mention in prose: its subcommand and option names are what it claims
    # A command or a synopsis gives what its subcommand requires (a reader copies it): `afofc run F/scenario.yaml`
    # without --out is refused by argparse.
    missing = [options[0] for options in _required(subcommand) if not any(o in words for o in options)]
    assert not missing, f"{where}: {subcommand} requires {missing}"
    if PLACEHOLDER.search(" ".join(words)):
        return  # a synopsis: its subcommand and option names are what it claims
    if subcommand in WITH_CHECK:
        code = main(words + ["--check"])
        assert code == 0, f"{where}: {capsys.readouterr().err.strip()}"
        assert not (tmp_path / "out").exists(), "--check wrote its --out"
    else:  # reproduce, list, check-model, animate, plot, recovery: no --check; the arguments parse
        build_parser().parse_args(words)


def _set_items() -> list[tuple[str, str]]:
    items = {}
    for page in PAGES:
        for match in re.finditer(r"--set[\s=]+('[^']*'|\"[^\"]*\"|[^\s`]+)", page.read_text()):
            item = " ".join(match.group(1).strip("'\"").split())  # a value may run over a line break
            if "=" in item and not PLACEHOLDER.match(item):
                items.setdefault(item, page.name)
    return sorted((where, item) for item, where in items.items())


@pytest.mark.parametrize("where, item", _set_items(), ids=[i for _, i in _set_items()])
def test_every_documented_set_names_a_scenario_field(where, item):
    from afofc_drake.studies.conditions import check_override

    key, _, value = item.partition("=")
    if key in ("field", "field.sub") or value == "...":  # the option's own synopsis
        return
    check_override(item, where)  # InputError naming a field no scenario has, or a tag no variant has


def _spec_examples() -> list[tuple[str, str]]:
    """(where, text) of every YAML block of the pages that is a study's spec (it has a base)."""
    found = []
    for page in PAGES:
        for block in FENCE.findall(page.read_text()):
            if re.search(r"^base:", block, re.MULTILINE):
                found.append((f"{page.name}: spec {len(found)}", block))
    return found


@pytest.mark.parametrize("where, text", _spec_examples(), ids=[w for w, _ in _spec_examples()])
def test_every_documented_spec_loads_and_checks(where, text, monkeypatch):
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.compare import compare_cases, load_compare_spec
    from afofc_drake.studies.sweep import expand, sweep_spec_from_text
    from afofc_drake.studies.tune import check_spec, load_tune_spec

    monkeypatch.chdir(ROOT)
    if re.search(r"^space:", text, re.MULTILINE):
        check_spec(load_tune_spec(text=text))
    elif re.search(r"^controllers:", text, re.MULTILINE):
        spec = load_compare_spec(text=text)
        cases, not_applicable = compare_cases(load_scenario(spec.base, spec.set), spec)
        assert cases and not not_applicable, [r.outcome.message for r in not_applicable]
    else:
        assert expand(sweep_spec_from_text(text))


RESULT_SPECS = sorted(p.relative_to(ROOT) for p in (ROOT / "docs" / "results").rglob("tune.yaml"))
RESULT_SCENARIOS = sorted(p.relative_to(ROOT) for name in ("scenario.yaml", "best.yaml")
                          for p in (ROOT / "docs" / "results").rglob(name))


def test_the_pages_hold_commands_and_results_to_check():
    assert len(COMMANDS) > 30 and len(RESULT_SCENARIOS) > 20, (len(COMMANDS), len(RESULT_SCENARIOS))
    assert len(COMMAND_FILES) > 20 and len(RESULT_SPECS) > 5, (len(COMMAND_FILES), len(RESULT_SPECS))
    # Each form the extraction must see, once: a code span over a line break, a --set whose value starts on the
    # next line, a fenced command continued with a backslash.
    commands = [c for _, c in COMMANDS]
    assert any("controller.joint_scale.source=per_unit_inverse_inertia" in c for c in commands)
    assert any(item.startswith("reference.offset=[0, -0.5, 0, 0.8") for _, item in _set_items())
    assert any(c.startswith("afofc arm ") and "--pace realtime" in c for c in commands)


@pytest.mark.parametrize("path", RESULT_SCENARIOS, ids=str)
def test_every_result_scenario_loads(path):
    from afofc_drake.scenario import load_scenario

    load_scenario(str(ROOT / path))


@pytest.mark.parametrize("path", RESULT_SPECS, ids=str)
def test_every_result_tune_spec_loads_and_checks(path, monkeypatch):
    """The tune spec each tune folder ran (its tune.yaml): what ``afofc tune`` would check before a trial."""
    from afofc_drake.studies.tune import check_spec, load_tune_spec

    monkeypatch.chdir(ROOT)
    check_spec(load_tune_spec(str(ROOT / path)))


def _scenario_examples() -> list[tuple[str, str]]:
    """(where, text) of every YAML block of the pages that is a scenario: its first key is a Scenario field."""
    import dataclasses

    from afofc_drake.scenario import Scenario

    fields = {f.name for f in dataclasses.fields(Scenario)}
    found = []
    for page in PAGES:
        for block in FENCE.findall(page.read_text()):
            first = re.match(r"\s*(\w+):", block)
            if first and first.group(1) in fields and not re.search(r"^base:", block, re.MULTILINE):
                found.append((f"{page.name}: scenario {len(found)}", block))
    return found


def test_the_pages_hold_a_scenario_example():
    assert any("loop.md" in where for where, _ in _scenario_examples())


@pytest.mark.parametrize("where, text", _scenario_examples(), ids=[w for w, _ in _scenario_examples()])
def test_every_documented_scenario_loads(where, text, tmp_path, monkeypatch):
    from afofc_drake.scenario import load_scenario

    monkeypatch.chdir(ROOT)  # a file it names (examples/...) is the repository's
    (tmp_path / "scenario.yaml").write_text(text)
    load_scenario(str(tmp_path / "scenario.yaml"))


def test_the_troubleshooting_page_quotes_its_runs_as_they_ended():
    """The lost run's line on the page is the committed run's message, and each of the page's runs is a committed
    result whose command the page gives."""
    import json

    page = (ROOT / "docs" / "troubleshooting.md").read_text()
    lost = json.loads((ROOT / "docs" / "results" / "troubleshooting" / "paper-lost" / "metrics.json").read_text())
    assert lost["status"] == "lost" and f"afofc: run lost: {lost['message']}; likely cause:" in page
    for folder in sorted((ROOT / "docs" / "results" / "troubleshooting").iterdir()):
        command = (folder / "command.txt").read_text().strip()
        assert command in page, f"{folder.name}: {command}"
    commands = [c for where, c in COMMANDS if where.startswith("troubleshooting.md")]
    assert len(commands) >= 8, commands


@pytest.mark.slow  # a run and its pages: about 20 s
def test_the_lost_run_ends_as_the_troubleshooting_page_says(tmp_path, capsys, monkeypatch):
    """`afofc run paper-output-feedback --set lost_error=1` (cut to the time it is lost): exit 1, the page's line."""
    monkeypatch.chdir(ROOT)
    out = tmp_path / "lost"
    code = main(["run", "paper-output-feedback", "--set", "lost_error=1", "--set", "duration=6", "--set",
                 "steady_start=5", "--out", str(out)])
    error = capsys.readouterr().err
    assert code == 1, error
    line = next(w for w in error.splitlines() if w.startswith("afofc: run lost: "))
    assert line.startswith("afofc: run lost: the arm is lost: joint 1's tracking error passed lost_error = 1 rad at "
                           "t = 4.7 s"), line
    assert line.endswith(f"; log in {out}/"), line  # the whole run's log, not a partial one
    assert (out / "metrics.json").is_file()
