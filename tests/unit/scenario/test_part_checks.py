"""Each part's config checks itself (``validate(context)``, beside its builder): a bad value is one line naming
the field, raised by ``load_scenario`` before anything is built."""

import pytest

from afofc_drake.scenario import load_scenario
from afofc_drake.validation import InputError


@pytest.mark.parametrize("override,field", [
    ("friction.viscous=[1, 2, 3]", "friction.viscous must have 2"), ("friction.coulomb=[-1]", "friction.coulomb"),
    ("payload.mass=-1", "payload.mass"), ("payload.at_time=20", "payload.at_time"),
    ("encoder.delay_samples=-1", "encoder.delay_samples"),
])
def test_bad_condition_values_are_named(override, field):
    with pytest.raises(InputError, match=field):
        load_scenario("paper-state-feedback", ["payload.mass=1.0", override] if "at_time" in override else [override])


def _configs():
    """Every config class a scenario composes that has a ``validate``: its sections and each slot's variants."""
    import dataclasses
    import typing

    from afofc_drake.scenario import Scenario
    from afofc_drake.scenario.loading import variants_of

    seen, todo = {}, [Scenario]
    while todo:
        cls = todo.pop()
        for hint in typing.get_type_hints(cls).values():
            for variant in variants_of(hint):
                if variant not in seen and dataclasses.is_dataclass(variant):
                    seen[variant] = None
                    todo.append(variant)
    return [cls for cls in seen if hasattr(cls, "validate")]


def test_every_part_checks_itself_with_the_one_signature():
    import inspect

    configs = _configs()
    names = {cls.__name__ for cls in configs}
    assert {"Fuzzy", "GainsConfig", "ObserverConfig", "ActuationConfig", "EncoderConfig", "SquareWave", "Iiwa",
            "LibraryRobot", "SamplingConfig", "PayloadConfig"} <= names, names
    for cls in configs:
        assert list(inspect.signature(cls.validate).parameters) == ["self", "context"], cls.__name__


def test_a_section_checked_alone_names_its_full_field():
    from afofc_drake.scenario import Fuzzy, JointScaleConfig
    from afofc_drake.validation import CheckContext

    with pytest.raises(InputError, match=r"^controller\.gains\.KP must have 3 entries"):
        Fuzzy().validate(CheckContext(prefix="controller", num_joints=3))
    with pytest.raises(InputError, match=r"^controller\.joint_scale\.source must be one of"):
        Fuzzy(joint_scale=JointScaleConfig(source="bogus")).validate(CheckContext(prefix="controller", num_joints=2))


@pytest.mark.parametrize("overrides,message", [
    # cross-part rules, each read by its part through the context: the tick, the duration, the plant
    (["sampling.period=0.003"], r"^sampling\.period must divide reference\.period / 2"),
    (["sampling.period=20"], r"^sampling\.period must be in \[0, duration\]"),
    (["actuation.limit=urdf"], r"^actuation\.limit: urdf, but the model file"),
    (["plant=!LibraryRobot {name: nope}"], r"^plant\.name: unknown robot 'nope'"),
])
def test_the_rules_that_read_another_part_name_the_field(overrides, message):
    with pytest.raises(InputError, match=message):
        load_scenario("paper-output-feedback", overrides)
