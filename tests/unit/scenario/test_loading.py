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
    path.write_text("base: paper-state-feedback\ngrid:\n  controller.fuzzy.gamma: [3000, 30000\n")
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


@pytest.mark.parametrize("override,message", [
    ("plant=!URDFArm {file: arm.urdf}",
     r"plant: unknown tag !URDFArm \(did you mean !UrdfArm\?\); one of !TwoLinkArm, !LibraryRobot, !UrdfArm$"),
    ("controller=!Fuzy {}", r"unknown tag !Fuzy \(did you mean !Fuzzy\?\); one of !Fuzzy, !Pd, !ComputedTorque"),
    ("observer.epsilon=0.005",
     r"observer.epsilon: unknown field \(did you mean eps\?\); observer has eps, H1, H2, discretisation$"),
    ("controller.robust.eps=0.1", (r"controller.robust.eps: unknown field \(did you mean eps0\?\); controller.robust "
                                  r"has gamma, eps0")),
    ("controller.gains.KP=[1, 2, 3]", r"^controller.gains.KP must have 2 entries \(one per joint\) or 1, got 3$"),
    ("controller.gains.Q=[1, 2, 3]", r"controller.gains.Q must have 4 entries \(2 per joint\), 2 .* or 1, got 3"),
    ("reference.amplitude=[1, 2, 3]", r"reference.amplitude must have 2 entries \(one per joint\) or 1, got 3"),
    ("fuzzy.gamma=3000", r"fuzzy is now inside the controller: write controller.fuzzy.gamma="),
    ("controller=pd", r"write controller=!Pd \{kp: \[...\], kd: \[...\]\}"),
    ("controller=!Pd {kp: [1, 2, 3]}", r"controller.kp must have 2 entries \(one per joint\) or 1, got 3"),
])
def test_errors_teach_the_shape(override, message):
    with pytest.raises(InputError, match=message):
        load_scenario("paper-output-feedback", [override])


def test_a_file_in_the_old_shape_is_one_line_naming_the_new_shape(tmp_path):
    old = tmp_path / "old.yaml"
    old.write_text("controller: computed-torque\ngains: {KP: [150, 150], KD: [120, 120]}\n"
                   "computed_torque: {model_mass_scale: 1.3}\n")
    with pytest.raises(InputError) as caught:
        load_scenario(str(old))
    text = str(caught.value)
    assert "\n" not in text and text.startswith(f"{old}: this file has the old shape"), text
    for new in ("controller: !ComputedTorque {kp: [...], kd: [...]}", "gains -> controller: !Fuzzy {gains: ...}",
                "computed_torque -> controller: !ComputedTorque {kp, kd, model_mass_scale}"):
        assert new in text, (new, text)


def test_a_scenario_holds_the_sections_of_its_controller_only():
    from afofc_drake.scenario import ComputedTorque, Fuzzy, Pd, dump_scenario

    pd = load_scenario("paper-state-feedback", ["controller=!Pd {kp: [4000], kd: [400]}"])
    assert isinstance(pd.controller, Pd) and pd.controller.kp == [4000.0, 4000.0]
    text = dump_scenario(pd)
    assert "controller: !Pd" in text and "gains" not in text and "fuzzy" not in text and "slotine" not in text
    ct = load_scenario("paper-state-feedback", ["controller=!ComputedTorque {model_mass_scale: 1.3}"])
    assert isinstance(ct.controller, ComputedTorque) and ct.controller.kp == [150.0, 150.0]
    assert isinstance(load_scenario("paper-state-feedback").controller, Fuzzy)
