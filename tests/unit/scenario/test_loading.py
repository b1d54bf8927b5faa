"""Loading scenarios and specs: a YAML syntax error is one line naming the file or the override, with line
and column; nothing is built or run."""

import pytest

from afofc_drake.scenario import load_scenario
from afofc_drake.studies.sweep import load_sweep_spec
from afofc_drake.validation import InputError


def test_a_syntax_error_in_a_scenario_file_names_the_file_line_and_column(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("duration: 4.0\nobserver: {eps: [\n")
    with pytest.raises(InputError) as caught:
        load_scenario(str(path))
    message = str(caught.value)
    assert message.startswith(f"{path}:3:1: YAML syntax error"), message
    assert "\n" not in message


def test_a_syntax_error_in_an_override_names_the_override():
    with pytest.raises(InputError) as caught:
        load_scenario("paper-output-feedback", ["observer={eps: ["])
    message = str(caught.value)
    assert message.startswith("override 'observer':") and "YAML syntax error" in message, message
    assert "{eps: [" in message and "\n" not in message


def test_a_syntax_error_in_a_sweep_spec_names_the_file(tmp_path):
    path = tmp_path / "spec.yaml"
    path.write_text("base: paper-state-feedback\ngrid:\n  fuzzy.gamma: [3000, 30000\n")
    with pytest.raises(InputError) as caught:
        load_sweep_spec(path)
    assert str(caught.value).startswith(f"{path}:"), caught.value
    assert "YAML syntax error" in str(caught.value)


def test_the_cli_prints_one_line_for_a_broken_file(tmp_path, capsys, no_diagram_build):
    from afofc_drake.cli import main

    path = tmp_path / "broken.yaml"
    path.write_text("plant: {m2: [\n")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"afofc: error: {path}:2:1: YAML syntax error") and "\n" not in err, err
    assert not (tmp_path / "out").exists()
