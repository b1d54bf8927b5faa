"""The sampled-data controller: its blocks' discrete updates against their formulas, the projection box
at every tick, and the trajectories approaching the continuous loop's as the period shrinks."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import DiscreteContactApproximation, MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput
from scipy.linalg import expm

from afofc_drake.diagrams.sensing import EncoderConfig, add_sensing
from afofc_drake.laws.adaptation import project, projected_step, projected_step_scalar
from afofc_drake.laws.fuzzy import paper_basis
from afofc_drake.loop import make_closed_loop_diagram, make_output_feedback_diagram
from afofc_drake.models.robots import weld_root
from afofc_drake.models.two_link import TwoLinkArm, two_link_urdf
from afofc_drake.scenario import FuzzyConfig, ObserverConfig, RobustConfig, load_scenario
from afofc_drake.simulation import make_simulator, simulate
from afofc_drake.systems import (
    AdaptiveFuzzyController,
    HighGainObserver,
    RobustAdaptiveTerm,
)
from afofc_drake.systems.law_with_state import set_held_values
from afofc_drake.validation import InputError


def _tick(system, context):
    """The discrete state after one periodic update of ``system`` at ``context``."""
    return system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).CopyToVector()


def test_sampled_observer_is_the_exact_zoh_of_eq_13():
    params, h = ObserverConfig(eps=0.01, H1=[1.5, 1.0], H2=[0.8, 1.0]), 0.004
    dut = HighGainObserver(params, 2, sample_period=h)
    continuous = HighGainObserver(params, 2)
    n = 2
    # Ad, Bd from the block exponential exp([[A, B], [0, 0]] h), independent of Drake's discretisation
    M = np.zeros((3 * n, 3 * n))
    M[:2 * n, :2 * n], M[:2 * n, 2 * n:] = continuous.A_obs, continuous.B_obs
    E = expm(M * h)
    context = dut.CreateDefaultContext()
    x, e1 = np.array([0.1, -0.2, 0.5, 0.3]), np.array([0.05, -0.02])
    context.SetDiscreteState(x)
    dut.get_input_port(0).FixValue(context, e1)
    step = E[:2 * n, :2 * n] @ x + E[:2 * n, 2 * n:] @ e1
    np.testing.assert_allclose(_tick(dut, context), step, rtol=1e-10)
    # the output is the estimate this tick's update makes, already at the tick (the current form)
    np.testing.assert_allclose(dut.get_output_port(0).Eval(context), step, rtol=1e-10)
    assert dut.num_continuous_states() == 0 and dut.HasDirectFeedthrough(0, 0)


def test_sampled_fuzzy_and_robust_steps_are_the_projected_law_and_stay_in_the_box():
    h, basis = 0.001, paper_basis()
    params = FuzzyConfig(gamma=5e4, lo=-1.0, hi=1.0, delta=0.1)
    dut = AdaptiveFuzzyController(basis, params, 2, sample_period=h)
    context = dut.CreateDefaultContext()
    rng = np.random.default_rng(7)
    for _ in range(5):
        theta = rng.uniform(-1.1, 1.1, 1250)
        x, s = rng.normal(size=4), rng.normal(size=2)
        context.SetDiscreteState(theta)
        dut.GetInputPort("x").FixValue(context, x)
        dut.GetInputPort("s").FixValue(context, s)
        rate = project(theta, 5e4 * np.outer(basis(x), s).reshape(-1, order="F"), -1.0, 1.0, 0.1)
        after = _tick(dut, context)
        np.testing.assert_allclose(after, np.clip(theta + h * rate, -1.1, 1.1), rtol=1e-9, atol=1e-12)
        assert after.min() >= -1.1 and after.max() <= 1.1  # by construction, even for a large h |rate|
    robust = RobustAdaptiveTerm(RobustConfig(gamma=1e6, eps0=0.01, lo=0.0, hi=2.0, delta=0.1), 2, sample_period=h)
    context = robust.CreateDefaultContext()
    context.SetDiscreteState([2.05])
    robust.GetInputPort("s").FixValue(context, np.array([0.5, -0.3]))
    assert _tick(robust, context)[0] <= 2.1


def test_projected_steps_clip_to_the_widened_box_in_arrays_and_in_floats():
    rng = np.random.default_rng(3)
    theta, rate = rng.uniform(-1.2, 1.2, 200), rng.normal(scale=300.0, size=200)
    expected = np.clip(theta + 0.001 * rate, -1.1, 1.1)
    np.testing.assert_array_equal(projected_step(theta, rate, 0.001, -1.0, 1.0, 0.1), expected)
    assert [projected_step_scalar(a, b, 0.001, -1.0, 1.0, 0.1) for a, b in zip(theta, rate)] == expected.tolist()


def _python_leaves(diagram, prefix: str = "") -> list[str]:
    """Paths of the LeafSystems written in Python inside ``diagram`` (Diagrams are looked into)."""
    leaves = []
    for system in diagram.GetSystems():
        if isinstance(system, Diagram):
            leaves += _python_leaves(system, f"{prefix}{system.get_name()}/")
        elif not type(system).__module__.startswith("pydrake"):
            leaves.append(prefix + system.get_name())
    return leaves


@pytest.mark.parametrize("fused", [True, False])
@pytest.mark.parametrize("period", [0.0, 0.001])
@pytest.mark.parametrize("preset", ["paper-output-feedback", "paper-state-feedback", "ur5-output-feedback"])
def test_the_loop_enters_python_once_per_evaluation_or_tick(monkeypatch, preset, period, fused):
    """The fuzzy controller's Python runs once per derivative evaluation of the continuous loop, and once per tick
    of the sampled one: fused, one ``controller_law`` computes both laws and the torque; unfused, the fuzzy
    controller's and the robust term's ``law`` each compute their output and their state's rate (or next value) in
    one call; sampled under output feedback, fused, the observer's step too (``ObservedControllerLaw``). C++
    Integrators or ZeroOrderHolds hold the states. Publishes add at most one call each."""
    from afofc_drake.systems.controller_law import ControllerLaw
    from afofc_drake.systems.fuzzy_law import FuzzyLaw
    from afofc_drake.systems.observed_controller_law import ObservedControllerLaw
    from afofc_drake.systems.robust_law import RobustLaw

    observed = fused and period > 0 and preset.endswith("output-feedback")
    laws = (ObservedControllerLaw,) if observed else (ControllerLaw,) if fused else (FuzzyLaw, RobustLaw)
    calls = {}
    for cls in (ControllerLaw, ObservedControllerLaw, FuzzyLaw, RobustLaw):
        original = cls._calc
        monkeypatch.setattr(cls, "_calc", lambda self, context, output, original=original, name=cls.__name__: (
            calls.__setitem__(name, calls.get(name, 0) + 1), original(self, context, output)))
    duration = 0.1
    scenario = load_scenario(preset, [f"sampling.period={period}", f"duration={duration}", "steady_start=0.05",
                                      f"controller.fused={str(fused).lower()}"])
    loop = make_closed_loop_diagram(scenario)
    expected = {"controller_law", "theta_monitor"} if fused else {"fuzzy_controller/law", "robust_term/law",
                                                                  "theta_monitor"}
    assert set(_python_leaves(loop.diagram)) == expected  # the rest is C++
    simulator = make_simulator(loop, scenario)
    simulator.AdvanceTo(duration)
    publishes = round(duration / scenario.log_period) + 1
    if period:
        budget = round(duration / period) + 1  # once after each tick, and once before the first (t = 0)
        assert min(calls.values()) >= budget - 1, calls
    else:
        budget = simulator.get_integrator().get_num_derivative_evaluations() + publishes
    assert set(calls) == {cls.__name__ for cls in laws} and max(calls.values()) <= budget, (calls, budget)


@pytest.mark.parametrize("period", [0.0, 0.001])
def test_observer_reference_and_ideal_encoder_are_drake_primitives(period):
    """No Python LeafSystem inside the observer and the reference, in either form (sampled, the fused controller's
    call makes the observer's step: the loop has no observer block then), and the sampled loop's ideal encoder is
    Drake's ZeroOrderHold holding the home posture until its first sample."""
    scenario = load_scenario("ur5-output-feedback", [f"sampling.period={period}", "duration=0.02", "steady_start=0.01"])
    loop = make_output_feedback_diagram(scenario)
    names = {system.get_name() for system in loop.diagram.GetSystems()}
    assert ("observer" in names) == (period == 0), names
    for name in ("observer", "reference") if period == 0 else ("reference",):
        python = _python_leaves(loop.subsystem(name))
        assert python == [], (name, python)
    if period:
        from pydrake.systems.primitives import ZeroOrderHold

        assert isinstance(loop.subsystem("encoder"), ZeroOrderHold)
        simulator = make_simulator(loop, scenario)
        hold = loop.subsystem("encoder")
        held = hold.get_output_port().Eval(hold.GetMyContextFromRoot(simulator.get_context()))
        np.testing.assert_array_equal(held, scenario.home)


def test_sampled_loop_holds_the_torque_between_ticks():
    """Read every 1 ms with ticks every 4 ms, the torque moves once a tick, always at the same place in the tick."""
    scenario = load_scenario("paper-output-feedback", ["sampling.period=0.004", "duration=0.1", "steady_start=0.05"])
    loop = make_output_feedback_diagram(scenario)
    names = {s.get_name() for s in loop.diagram.GetSystems()}
    assert {"encoder", "reference", "controller_state"} <= names  # the observer's step is in the controller's call
    simulator = make_simulator(loop, scenario)
    split = loop.subsystem("controller_split")  # its first output: the controller's tau
    tau = []
    for t in np.arange(1, 101) * 1e-3:
        simulator.AdvanceTo(t)
        tau.append(split.get_output_port(0).Eval(split.GetMyContextFromRoot(simulator.get_context())))
    changes = np.flatnonzero(np.any(np.abs(np.diff(tau, axis=0)) > 0, axis=1)) + 1  # samples where tau moves
    assert len(changes) > 5 and len(set(changes % 4)) == 1 and np.all(np.diff(changes) == 4), changes


@pytest.mark.slow
def test_sampled_trajectories_approach_the_continuous_one_as_the_period_shrinks():
    short = ["duration=5", "steady_start=2.5"]  # one reference jump and the start of the next half-period
    q_continuous = simulate(load_scenario("paper-output-feedback", short)).arrays["q"]
    periods = [0.004, 0.002, 0.001, 0.0005]
    deviation = []
    for h in periods:
        run = simulate(load_scenario("paper-output-feedback", [*short, f"sampling.period={h}"]))
        assert run.ok
        deviation.append(np.max(np.abs(run.arrays["q"] - q_continuous), axis=0))
    deviation = np.array(deviation)
    for j in range(2):
        assert np.all(np.diff(deviation[:, j]) < 0), f"joint {j + 1}: {deviation[:, j]}"
    order = np.polyfit(np.log(periods), np.log(deviation), 1)[0]
    assert np.all(order > 0.8), f"fitted order {order}"


def test_sampled_reference_is_exact_at_every_tick():
    from pydrake.systems.primitives import LogVectorOutput

    from afofc_drake.laws.reference import filtered_square_wave
    from afofc_drake.scenario import SquareWave
    from afofc_drake.systems import SquareWaveReference

    params = SquareWave(period=2.0, amplitude=[0.5, 0.2], offset=[0.3, -1.0], wn=3.0)
    builder = DiagramBuilder()
    h = 0.004
    ref = builder.AddSystem(SquareWaveReference(params, 2, sample_period=h))
    held = LogVectorOutput(ref.GetOutputPort("x_desired"), builder, publish_period=h)
    now = LogVectorOutput(ref.GetOutputPort("v_desired"), builder, publish_period=0.02)
    now_q = LogVectorOutput(ref.GetOutputPort("q_desired"), builder, publish_period=0.02)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(4.0)
    data = held.FindLog(simulator.get_context())
    # a log at t_k sees the value held over [t_k-1, t_k): the reference at the previous tick
    t_prev = np.maximum(data.sample_times() - h, 0.0)
    expected = np.hstack([filtered_square_wave(t_prev, params), filtered_square_wave(t_prev, params, derivative=True)])
    err = np.max(np.abs(data.data().T - expected))
    assert ref.num_continuous_states() == 0 and err < 1e-12, f"max |x_d - closed form| at the ticks = {err:.2e}"
    # read before its update (for a discrete plant), the reference gives this tick's value at the tick
    builder = DiagramBuilder()
    ahead = builder.AddSystem(SquareWaveReference(params, 2, sample_period=h, read_before_update=True))
    log_ahead = LogVectorOutput(ahead.GetOutputPort("x_desired"), builder, publish_period=h)
    logged_ahead = {name: LogVectorOutput(ahead.GetOutputPort(name), builder, publish_period=0.02)
                    for name in ("q_desired", "v_desired")}
    simulator_ahead = Simulator(builder.Build())
    simulator_ahead.AdvanceTo(4.0)
    data = log_ahead.FindLog(simulator_ahead.get_context())
    t = data.sample_times()
    expected = np.hstack([filtered_square_wave(t, params), filtered_square_wave(t, params, derivative=True)])
    err = np.max(np.abs(data.data().T - expected))
    assert err < 1e-12, f"max |x_d - closed form| at the ticks, read before the update = {err:.2e}"
    # what the loggers read (q_desired, v_desired) is the reference at the tick itself, in both forms
    for log, context, derivative in [(now_q, simulator.get_context(), False), (now, simulator.get_context(), True),
                                     (logged_ahead["q_desired"], simulator_ahead.get_context(), False),
                                     (logged_ahead["v_desired"], simulator_ahead.get_context(), True)]:
        data = log.FindLog(context)
        logged_err = np.max(np.abs(data.data().T - filtered_square_wave(data.sample_times(), params, derivative)))
        assert data.sample_times()[-1] == pytest.approx(4.0) and logged_err < 1e-12, logged_err
    with pytest.raises(Exception, match="must divide"):
        SquareWaveReference(params, 2, sample_period=0.003)
    from afofc_drake.validation import InputError

    with pytest.raises(InputError, match="sampling.period must divide"):
        load_scenario("tuned-output-feedback", ["sampling.period=0.006"])


def _plant_under_held_torque(h: float, discrete: bool, approximation: str = "lagged", duration: float = 1.0):
    """q(duration) of the vertical two-link arm under a torque of two sines at 3 and 5 rad/s held every h: on a
    discrete plant of step h, or on the continuous plant integrated to 1e-10."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import Sine, ZeroOrderHold

    from afofc_drake.diagrams.plant import add_plant
    from afofc_drake.models.two_link import TwoLinkArm

    builder = DiagramBuilder()
    added = add_plant(config=TwoLinkArm(vertical=True), builder=builder, home=[0.3, -0.2],
                      time_step=h if discrete else 0.0, approximation=approximation)
    source = builder.AddSystem(Sine(np.array([20.0, 8.0]), np.array([3.0, 5.0]), np.zeros(2)))
    hold = builder.AddSystem(ZeroOrderHold(h, 2))
    builder.Connect(source.get_output_port(0), hold.get_input_port())
    builder.Connect(hold.get_output_port(), added.torque_input)
    simulator = Simulator(builder.Build())
    if not discrete:
        simulator.get_mutable_integrator().set_target_accuracy(1e-10)
        simulator.get_mutable_integrator().set_maximum_step_size(h)
    simulator.AdvanceTo(duration)
    return added.plant.GetPositions(added.plant.GetMyContextFromRoot(simulator.get_context()))


@pytest.mark.parametrize("approximation", ["lagged", "sap"])
def test_the_discrete_plant_approaches_the_continuous_one_at_first_order(approximation):
    """Measured: halving the step halves the difference (first order), 4.2e-3 rad after 1 s at 1 ms."""
    errors = [np.max(np.abs(_plant_under_held_torque(h, True, approximation) - _plant_under_held_torque(h, False)))
              for h in (4e-3, 2e-3, 1e-3)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(1.9 < r < 2.1 for r in ratios), (errors, ratios)
    assert errors[2] < 5e-3, errors


def test_the_discrete_loop_ticks_in_the_documented_order():
    """A discrete plant reads its torque before the tick's updates, and the controller computes that torque from
    this tick's q and reference: the reference moves at t = h, the torque answers it at the same tick, and the
    plant moves at the next. On a continuous plant the sampled controller reads the samples the encoder took at
    the tick, and the torque it holds from that tick on shows in the log (the hold's value before a tick's
    updates) at the next tick, 2h."""
    h = 0.001
    common = [f"sampling.period={h}", f"log_period={h}", "duration=0.01", "steady_start=0.005",
              "controller=!Pd {kp: [100], kd: [10]}"]
    for plant, expected in (("discrete", [h, h, 2 * h]), ("continuous", [h, 2 * h, 2 * h])):
        a = simulate(load_scenario("paper-state-feedback", [*common, f"sampling.plant={plant}"])).arrays
        first = {key: a["t"][np.argmax(np.any(np.abs(a[key] - a[key][0]) > 0, axis=1))]
                 for key in ("q_desired", "tau", "q")}
        np.testing.assert_allclose([first["q_desired"], first["tau"], first["q"]], expected, rtol=1e-9,
                                   err_msg=f"{plant} plant: the first moves of q_d, tau and q")
    with pytest.raises(InputError, match="sampling.plant: discrete steps the plant on the controller's clock"):
        load_scenario("paper-state-feedback", ["sampling.plant=discrete"])
    with pytest.raises(InputError, match="sampling.discrete_approximation must be one of"):
        load_scenario("paper-state-feedback", ["sampling.period=0.001", "sampling.discrete_approximation=tamsi"])


def _readings_on_a_falling_arm(sampled_output_ports: bool, counts: int, delay: int) -> np.ndarray:
    """Every tick's measured q of the vertical two-link arm falling from (0.3, -0.2) rad under zero torque on a
    discrete plant (1 ms, lagged), read by ``add_sensing``: on a plant with sampled output ports (its step an
    unrestricted update, before the encoder's sample: the sample reads the step's q), as an encoder sampling at each
    tick; on one without (its step and the sample one event: the plant's held q is the sample), through
    ``held_by_plant``."""
    h, q0, arm = 0.001, np.array([0.3, -0.2]), TwoLinkArm(vertical=True)
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(h))
    plant.set_discrete_contact_approximation(DiscreteContactApproximation.kLagged)
    plant.SetUseSampledOutputPorts(sampled_output_ports)
    (model,) = Parser(plant).AddModelsFromString(two_link_urdf(arm), "urdf")
    weld_root(plant, model)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -arm.g])
    plant.Finalize()
    torque = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    encoder = EncoderConfig(counts_per_rev=counts, delay_samples=delay, sample_period=h)
    q_port, held = add_sensing(config=encoder, builder=builder, state=plant.get_state_output_port(), q0=q0,
                               sample_period=h, held_by_plant=not sampled_output_ports)
    logger = LogVectorOutput(q_port, builder, publish_period=h)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q0)
    set_held_values(diagram, held, context)
    simulator.AdvanceTo(0.2)
    return logger.FindLog(context).data().T


@pytest.mark.parametrize("counts, delay", [(0, 0), (4096, 0), (0, 1), (4096, 2)])
def test_on_a_discrete_plant_the_held_q_reads_as_an_encoder_sampling_after_each_step(counts, delay):
    """The loop's discrete plant has no sampled output ports (its step a discrete update, its outputs computed
    only when read) and its sensing reads its held q (``add_sensing(held_by_plant=True)``): every reading equals,
    to the last bit, that of an encoder sampling the step's q on a plant whose step comes before the samples."""
    sampled = _readings_on_a_falling_arm(True, counts, delay)
    held = _readings_on_a_falling_arm(False, counts, delay)
    np.testing.assert_array_equal(held, sampled)
    assert np.ptp(held[:, 0]) > 0.05  # the arm fell: the readings are not constants


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_on_the_discrete_plant_the_controller_reads_this_ticks_q_or_the_encoders_delay(delay):
    """q as the controller reads it, against the plant's own q at every tick: equal, or delay_samples ticks late
    (the encoder rounding to 2^20 counts, so its Python form runs)."""
    h = 0.001
    scenario = load_scenario("tuned-output-feedback", [f"log_period={h}", "duration=0.3", "steady_start=0.1",
                                                       "encoder.counts_per_rev=1048576",
                                                       f"encoder.delay_samples={delay}"])
    a = simulate(scenario).arrays
    step = 2 * np.pi / 1048576
    true_q = np.round(a["q"] / step) * step
    late = np.vstack([np.repeat(true_q[:1], delay, axis=0), true_q[:len(true_q) - delay]])
    np.testing.assert_allclose(a["q_measured"], late, atol=1e-12, err_msg=f"delay {delay}")
    assert np.ptp(a["q"][:, 0]) > 100 * step  # the arm moved: the comparison is not of constants


@pytest.mark.parametrize("log_period, closed_form", [(0.008, False), (0.01, True)])
def test_a_log_between_ticks_reads_the_closed_form_and_a_log_at_ticks_the_reference_itself(log_period, closed_form):
    from afofc_drake.laws.reference import filtered_square_wave

    scenario = load_scenario("paper-output-feedback", ["sampling.period=0.004", "duration=4.4", "steady_start=4",
                                                       f"log_period={log_period}"])
    loop = make_output_feedback_diagram(scenario)
    names = {s.get_name() for s in loop.diagram.GetSystems()}
    assert ("reference_closed_form" in names) == closed_form, names
    arrays = simulate(loop).arrays
    for key, derivative in (("q_desired", False), ("v_desired", True)):
        err = np.max(np.abs(arrays[key] - filtered_square_wave(arrays["t"], scenario.reference, derivative)))
        assert err < 1e-12, f"{key}: max |logged - closed form| = {err:.2e} with log_period {log_period}"


def test_a_discrete_loop_advanced_in_pieces_between_looks_logs_what_one_advance_logs():
    from afofc_drake.simulation import collect_arrays

    scenario = load_scenario("paper-output-feedback", ["duration=1.2", "steady_start=0.6", "sampling.period=0.001",
                                                       "sampling.plant=discrete", "encoder.noise_std=0.001"])
    run = simulate(scenario)
    loop = make_closed_loop_diagram(scenario)
    assert loop.diagram.num_continuous_states() == 0, "simulate advances such a loop in pieces"
    simulator = make_simulator(loop, scenario)
    simulator.Initialize()
    simulator.AdvanceTo(scenario.duration)  # at once, no monitor
    plain = collect_arrays(loop, simulator.get_context())
    assert run.status == "ok" and run.metrics.t_end == scenario.duration
    assert set(run.arrays) == set(plain)
    for name, values in plain.items():
        np.testing.assert_array_equal(run.arrays[name], values, err_msg=name)
