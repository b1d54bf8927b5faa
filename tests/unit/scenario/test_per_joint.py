"""Per-joint lists sized by the arm: one entry applies to every joint, controller.gains.Q's two to positions and velocities,
an empty offset is the arm's own home; sized lists are kept, and a wrong length is still named."""

import numpy as np
import pytest

from afofc_drake.models.plant_config import LibraryRobot, plant_home
from afofc_drake.scenario import dump_scenario, load_scenario
from afofc_drake.scenario.loading import PRESET_DIR
from afofc_drake.validation import InputError

UR3 = "plant=!LibraryRobot {name: ur3}"


def test_one_entry_applies_to_every_joint_and_q_takes_positions_then_velocities():
    s = load_scenario("arm-output-feedback", [UR3, "controller.gains.Q=[30.0, 1.0]"])
    assert s.num_joints == 6
    assert s.controller.gains.KP == [150.0] * 6 and s.observer.H1 == [1.0] * 6 and s.reference.amplitude == [0.5] * 6
    assert s.controller.gains.Q == [30.0] * 6 + [1.0] * 6


def test_an_empty_offset_is_the_arms_own_home_and_the_dump_is_explicit():
    s = load_scenario("arm-output-feedback", [UR3])
    np.testing.assert_array_equal(s.reference.offset, plant_home(LibraryRobot("ur3"), [0.5] * 6, 2.0))
    assert "offset: []" not in dump_scenario(s) and len(s.reference.offset) == 6


def test_sized_lists_are_kept():
    offset = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]
    s = load_scenario("arm-output-feedback", [UR3, f"reference.offset={offset}", "controller.gains.KP=[1, 2, 3, 4, 5, 6]"])
    assert s.reference.offset == offset and s.controller.gains.KP == [1, 2, 3, 4, 5, 6]


def test_a_wrong_length_is_still_named():
    with pytest.raises(InputError, match="controller.gains.KD must have 6 entries"):
        load_scenario("arm-output-feedback", [UR3, "controller.gains.KD=[1, 2]"])


def test_the_paper_and_ur5_presets_are_read_as_written():
    """Their lists are sized already: loading changes none of them."""
    from pydrake.common.yaml import yaml_load

    for name in ("paper-output-feedback", "tuned-output-feedback", "ur5-output-feedback"):
        raw = yaml_load(filename=str(PRESET_DIR / f"{name}.yaml"))
        s = load_scenario(name)
        for section, field in (("gains", "KP"), ("gains", "Q"), ("reference", "offset"), ("observer", "H1")):
            if field in raw.get(section, {}):
                assert getattr(getattr(s, section), field) == raw[section][field], (name, section, field)
