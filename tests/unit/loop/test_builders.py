"""The loop's builders as Drake writes them (config first, every argument by keyword), the plant's own friction
in the plant's part, and a scenario checked once: by its type, not by a cache."""

import importlib
import inspect
import pickle
import pkgutil
import textwrap

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

import afofc_drake.diagrams
import afofc_drake.loop
from afofc_drake.diagrams.actuation import ActuationConfig, DisturbanceConfig, add_actuation
from afofc_drake.diagrams.plant import add_plant
from afofc_drake.laws.friction import friction_torque
from afofc_drake.loop import make_closed_loop_diagram
from afofc_drake.models import TwoLinkArm
from afofc_drake.scenario import CheckedScenario, FrictionConfig, check_scenario, dump_scenario, load_scenario, plain
from afofc_drake.scenario import scenario as scenario_module


def _builders():
    """Every public ``add_*`` function defined in the diagrams and loop stages: (module.name, function)."""
    found = {}
    for package in (afofc_drake.diagrams, afofc_drake.loop):
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            module = importlib.import_module(info.name)
            for name, function in inspect.getmembers(module, inspect.isfunction):
                if name.startswith("add_") and function.__module__ == module.__name__:
                    found[f"{module.__name__}.{name}"] = function
    return found


def test_every_builder_takes_keyword_arguments_only_and_its_config_first():
    builders = _builders()
    assert {"afofc_drake.diagrams.actuation.add_actuation", "afofc_drake.diagrams.plant.add_plant",
            "afofc_drake.loop.closed_loop.add_controller_parts"} <= set(builders)
    for where, function in builders.items():
        parameters = list(inspect.signature(function).parameters.values())
        positional = [p.name for p in parameters if p.kind not in (p.KEYWORD_ONLY, p.VAR_KEYWORD)]
        assert not positional, f"{where} takes {positional} by position"
        names = [p.name for p in parameters if p.kind == p.KEYWORD_ONLY]
        if "config" in names:
            assert names[0] == "config", f"{where}: config is not first ({names})"


def test_the_plants_friction_is_added_by_the_plants_builder_behind_its_torque_input():
    """torque_with_friction = the applied torque + tau_f(q') (``laws.friction``), at a velocity set by hand."""
    friction = FrictionConfig(viscous=[2.0, 0.5], coulomb=[0.3, 1.0], velocity_scale=0.1)
    builder = DiagramBuilder()
    added = add_plant(config=TwoLinkArm(), builder=builder, home=[0.0, 0.0], friction=friction)
    tau = builder.ExportInput(added.torque_input, "tau")
    diagram = builder.Build()
    names = {s.get_name() for s in diagram.GetSystems()}
    assert {"plant", "joint_friction", "torque_with_friction"} <= names
    context = diagram.CreateDefaultContext()
    plant = diagram.GetSubsystemByName("plant")
    v = np.array([0.4, -0.05])
    plant.SetVelocities(plant.GetMyMutableContextFromRoot(context), v)
    diagram.get_input_port(tau).FixValue(context, [1.5, -2.0])
    adder = diagram.GetSubsystemByName("torque_with_friction")
    np.testing.assert_allclose(adder.get_output_port().Eval(adder.GetMyContextFromRoot(context)),
                               np.array([1.5, -2.0]) + friction_torque(v, friction.viscous, friction.coulomb, 0.1),
                               rtol=1e-14)


def test_the_actuation_adds_no_friction_and_no_block_when_it_has_neither_limit_nor_disturbance():
    builder = DiagramBuilder()
    added = add_plant(config=TwoLinkArm(), builder=builder, home=[0.0, 0.0])
    source = builder.AddNamedSystem("tau", ConstantVectorSource([0.0, 0.0]))
    applied = add_actuation(config=ActuationConfig(), disturbance=DisturbanceConfig(), builder=builder,
                            plant_config=TwoLinkArm(), tau=source.get_output_port(), plant_torque=added.torque_input)
    assert applied is source.get_output_port()
    assert {s.get_name() for s in builder.GetSystems()} == {"plant", "tau"}


def test_a_checked_scenario_pickles_as_its_yaml_and_is_not_checked_again(monkeypatch):
    checked = load_scenario("paper-output-feedback")
    assert isinstance(checked, CheckedScenario)
    text = pickle.dumps(checked)

    def refuse(*_a, **_k):
        raise AssertionError("checked again")

    monkeypatch.setattr(scenario_module, "validate_plant", refuse)
    back = pickle.loads(text)
    assert isinstance(back, CheckedScenario) and dump_scenario(back) == dump_scenario(checked)
    assert check_scenario(back) is back
    make_closed_loop_diagram(back)  # built as it is
    with pytest.raises(AssertionError, match="checked again"):
        make_closed_loop_diagram(plain(back))  # a plain Scenario is checked


def test_a_python_factory_is_called_once_for_a_loaded_scenario_and_its_build(tmp_path):
    factory = tmp_path / "counted_pd.py"
    factory.write_text(textwrap.dedent("""
        import numpy as np
        from pydrake.systems.primitives import MatrixGain
        from afofc_drake.diagrams.controllers import ControllerOutputs

        CALLS = []

        def make(kp):
            CALLS.append(kp)
            def add(*, builder, inputs):
                n = inputs.num_joints
                pd = builder.AddNamedSystem("counted_pd", MatrixGain(np.hstack([np.diag(kp), np.diag(kp)])))
                builder.Connect(inputs.e, pd.get_input_port())
                return ControllerOutputs(pd.get_output_port(), np.full(n, np.inf))
            return add
        """))
    from afofc_drake.diagrams.controllers.python import _module

    calls = _module(str(factory), "controller").CALLS
    controller = f"controller=!Python {{factory: '{factory}:make', params: {{kp: [100, 100]}}}}"
    checked = load_scenario("paper-state-feedback", [controller])
    assert len(calls) == 1  # by the check, which bound the params to the signature before
    loop = make_closed_loop_diagram(checked)
    assert len(calls) == 1 and "counted_pd" in {s.get_name() for s in loop.diagram.GetSystems()}
    make_closed_loop_diagram(plain(checked))  # a plain scenario: one check and one build, one call
    assert len(calls) == 2
    assert callable(pickle.loads(pickle.dumps(checked)).slot_builder)  # a worker's copy makes its builder once, on first use
    assert len(calls) == 3
