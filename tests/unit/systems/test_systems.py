"""Each LeafSystem against its formula; observer and reference against closed forms."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, MatrixGain

from afofc_drake.laws.adaptation import project
from afofc_drake.laws.fuzzy import AdditiveBasis, paper_basis
from afofc_drake.laws.reference import filtered_square_wave
from afofc_drake.scenario import FuzzyConfig, ObserverConfig, RobustConfig, SquareWave
from afofc_drake.systems import (
    AdaptiveFuzzyController,
    HighGainObserver,
    RobustAdaptiveTerm,
    SquareWaveReference,
)
from afofc_drake.systems.sliding_gain import sliding_gain_matrix
from afofc_drake.validation import CheckContext, InputError


def ports(system):
    ins = {system.get_input_port(i).get_name(): system.get_input_port(i).size() for i in range(system.num_input_ports())}
    outs = {system.get_output_port(i).get_name(): system.get_output_port(i).size() for i in range(system.num_output_ports())}
    return ins, outs


def test_observer_ports_derivatives_and_no_feedthrough():
    params = ObserverConfig(eps=0.02, H1=[1.5, 2.0], H2=[0.7, 1.2])
    dut = HighGainObserver(params)
    assert ports(dut) == ({"e1": 2}, {"e_hat": 4})
    assert not dut.HasDirectFeedthrough(0, 0)
    rng = np.random.default_rng(0)
    context = dut.CreateDefaultContext()
    for _ in range(5):
        x, e1 = rng.normal(size=4), rng.normal(size=2)
        context.SetContinuousState(x)
        dut.get_input_port(0).FixValue(context, e1)
        innov = e1 - x[:2]
        expected = np.concatenate([x[2:] + np.array([1.5, 2.0]) / 0.02 * innov, np.array([0.7, 1.2]) / 0.02**2 * innov])
        np.testing.assert_allclose(dut.EvalTimeDerivatives(context).CopyToVector(), expected, rtol=1e-13)
        np.testing.assert_array_equal(dut.get_output_port(0).Eval(context), x)


def _observer_steady_error(eps):
    from pydrake.systems.primitives import Sine

    builder = DiagramBuilder()
    source = builder.AddSystem(Sine(amplitude=1.0, frequency=1.0, phase=0.0, size=2))
    obs = builder.AddSystem(HighGainObserver(ObserverConfig(eps=eps)))
    builder.Connect(source.get_output_port(0), obs.get_input_port(0))
    log = LogVectorOutput(obs.get_output_port(0), builder, publish_period=0.01)
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-10)
    sim.AdvanceTo(8.0)
    data = log.FindLog(sim.get_context())
    t, x = data.sample_times(), data.data()
    late = t >= 4.0
    return np.max(np.abs(x[:2, late] - np.sin(t[late]))), np.max(np.abs(x[2:, late] - np.cos(t[late])))


def test_observer_converges_and_error_scales_with_eps():
    _, e2_err_a = _observer_steady_error(0.02)
    e1_err_b, e2_err_b = _observer_steady_error(0.01)
    assert e2_err_a < 0.05 and e2_err_b < 0.025, (e2_err_a, e2_err_b)
    ratio = e2_err_a / e2_err_b
    # e2 error of a sinusoid is O(eps) (the first-order term H1 eps / H2 of the error transfer)
    assert 1.6 < ratio < 2.4, f"halving eps should about halve the e2 error, ratio {ratio:.2f}"
    assert e1_err_b < e2_err_b  # position estimate error is O(eps^2), smaller still


@pytest.mark.parametrize("basis,n", [(paper_basis(), 2), (AdditiveBasis(3, home=[0.2, -1.0, 0.5]), 3)])
def test_fuzzy_controller_ports_outputs_and_derivatives(basis, n):
    """The paper's grid and the additive rule base alike: one xi shared by every joint, tau_d = Theta^T xi."""
    params = FuzzyConfig(gamma=50.0, lo=-2.0, hi=3.0, delta=0.2)
    dut = AdaptiveFuzzyController(basis, params, n)
    R = basis.num_rules
    assert ports(dut) == ({"x": 2 * n, "s": n}, {"tau_d": n, "theta": R * n})  # 25 n^2 for the additive base
    assert dut.HasDirectFeedthrough(0, 0) and not dut.HasDirectFeedthrough(0, 1)  # x -> tau_d, nothing -> theta
    rng = np.random.default_rng(1)
    context = dut.CreateDefaultContext()
    for _ in range(5):
        theta = rng.uniform(-2.2, 3.2, R * n)  # also inside the boundary layer
        x, s = rng.normal(size=2 * n), rng.normal(size=n)
        context.SetContinuousState(theta)
        dut.GetInputPort("x").FixValue(context, x)
        dut.GetInputPort("s").FixValue(context, s)
        xi = basis(x)
        np.testing.assert_allclose(dut.GetOutputPort("tau_d").Eval(context), theta.reshape(R, n, order="F").T @ xi,
                                   rtol=1e-12)
        np.testing.assert_array_equal(dut.GetOutputPort("theta").Eval(context), theta)
        expected = project(theta, 50.0 * np.outer(xi, s).reshape(-1, order="F"), -2.0, 3.0, 0.2)
        np.testing.assert_allclose(dut.EvalTimeDerivatives(context).CopyToVector(), expected, rtol=1e-12)


def test_robust_term_ports_outputs_and_derivatives():
    params = RobustConfig(gamma=40.0, eps0=0.05, lo=0.0, hi=5.0, delta=0.1, theta_s0=1.0)
    dut = RobustAdaptiveTerm(params)
    assert ports(dut) == ({"s": 2}, {"tau_s": 2, "theta_s": 1})
    context = dut.CreateDefaultContext()
    assert dut.GetOutputPort("theta_s").Eval(context)[0] == 1.0
    rng = np.random.default_rng(2)
    for theta_s in (2.5, 5.05, -0.05):
        s = rng.normal(scale=0.1, size=2)
        context.SetContinuousState([theta_s])
        dut.GetInputPort("s").FixValue(context, s)
        np.testing.assert_allclose(dut.GetOutputPort("tau_s").Eval(context), theta_s * np.tanh(s / 0.05), rtol=1e-13)
        raw = 40.0 * s @ np.tanh(s / 0.05)
        assert raw >= 0
        expected = project(np.array([theta_s]), np.array([raw]), 0.0, 5.0, 0.1)
        np.testing.assert_allclose(dut.EvalTimeDerivatives(context).CopyToVector(), expected, rtol=1e-13)


def test_reference_matches_closed_form_over_two_periods():
    params = SquareWave(period=8.0, amplitude=[1.0, 1.0], wn=2.0)
    builder = DiagramBuilder()
    ref = builder.AddSystem(SquareWaveReference(params))
    assert ports(ref) == ({}, {"q_desired": 2, "v_desired": 2, "x_desired": 4, "a_desired": 2})
    logs = {name: LogVectorOutput(ref.GetOutputPort(name), builder, publish_period=0.01)
            for name in ("q_desired", "v_desired", "x_desired", "a_desired")}
    diagram = builder.Build()
    sim = Simulator(diagram)
    sim.get_mutable_integrator().set_target_accuracy(1e-9)
    sim.AdvanceTo(16.0)
    q = logs["q_desired"].FindLog(sim.get_context())
    t = q.sample_times()
    expected = filtered_square_wave(t, params).T
    err = np.max(np.abs(q.data() - expected))
    assert err < 1e-6, f"max |q_d - closed form| = {err:.2e}"
    # v and a against the derivatives of the step responses (jump instants excluded: a jumps there)
    wn, v_exp, a_exp = params.wn, np.zeros_like(t), np.zeros_like(t)
    for k, size in enumerate([1.0, -2.0, 2.0, -2.0]):
        tau = np.maximum(t - 4.0 * k, 0.0)
        v_exp += size * wn**2 * tau * np.exp(-wn * tau)
        a_exp += np.where(t >= 4.0 * k, size * wn**2 * (1 - wn * tau) * np.exp(-wn * tau), 0.0)
    away = np.min(np.abs(t[:, None] - np.array([0.0, 4.0, 8.0, 12.0])[None, :]), axis=1) > 1e-6
    v = logs["v_desired"].FindLog(sim.get_context()).data()
    a = logs["a_desired"].FindLog(sim.get_context()).data()
    np.testing.assert_allclose(v[:, away], np.tile(v_exp[away], (2, 1)), atol=1e-5)
    np.testing.assert_allclose(a[:, away], np.tile(a_exp[away], (2, 1)), atol=1e-5)
    x = logs["x_desired"].FindLog(sim.get_context()).data()
    np.testing.assert_array_equal(x, np.vstack([q.data(), v]))


def test_filtered_square_wave_closed_form_basics():
    params = SquareWave()
    assert filtered_square_wave(np.array([0.0]), params)[0, 0] == 0.0
    # end of the first half period: 1 - (1 + 8) e^-8
    assert filtered_square_wave(np.array([4.0 - 1e-12]), params)[0, 1] == pytest.approx(1 - 9 * np.exp(-8), abs=1e-9)


def test_reference_with_per_joint_amplitude_and_home_offset_matches_closed_form():
    params = SquareWave(period=2.0, amplitude=[0.5, 0.2, 0.1], offset=[0.3, -1.57, 1.0], wn=3.0)
    builder = DiagramBuilder()
    ref = builder.AddSystem(SquareWaveReference(params, 3))
    log = LogVectorOutput(ref.GetOutputPort("q_desired"), builder, publish_period=0.01)
    sim = Simulator(builder.Build())
    sim.get_mutable_integrator().set_target_accuracy(1e-9)
    context = ref.GetMyContextFromRoot(sim.get_context())
    np.testing.assert_array_equal(ref.GetOutputPort("q_desired").Eval(context), params.offset)  # at rest at home
    sim.AdvanceTo(4.0)
    data = log.FindLog(sim.get_context())
    err = np.max(np.abs(data.data().T - filtered_square_wave(data.sample_times(), params)))
    assert err < 1e-6, f"max |q_d - closed form| = {err:.2e}"
    with pytest.raises(InputError, match="reference.offset must have 2 entries"):
        SquareWaveReference(SquareWave(offset=[0.0]), 2)


def test_sliding_gain_is_a_matrix_gain_of_B_T_P():
    KP, KD, Q = np.diag([150.0, 150.0]), np.diag([120.0, 120.0]), np.eye(4)
    gain = MatrixGain(sliding_gain_matrix(KP, KD, Q, phi_g0=2.0))  # as the fuzzy controller's builder adds it
    context = gain.CreateDefaultContext()
    e = np.array([0.1, -0.2, 0.3, 0.4])
    gain.get_input_port(0).FixValue(context, e)
    p12, p22 = 1 / 300, (1 + 2 / 300) / 240  # scalar Lyapunov closed form
    np.testing.assert_allclose(gain.get_output_port(0).Eval(context), 2.0 * (p12 * e[:2] + p22 * e[2:]), rtol=1e-10)
    assert sliding_gain_matrix(KP, KD, Q, 1.0).shape == (2, 4)


@pytest.mark.parametrize("make,field", [
    (lambda: HighGainObserver(ObserverConfig(eps=0.0)), "eps"),
    (lambda: HighGainObserver(ObserverConfig(H1=[1.0, -1.0])), "H1"),
    (lambda: HighGainObserver(ObserverConfig(H2=[1.0, 0.0])), "H2"),
    (lambda: HighGainObserver(ObserverConfig(H1=[1.0, 1.0, 1.0])), "H1"),
    (lambda: AdaptiveFuzzyController(paper_basis(), FuzzyConfig(gamma=0.0)), "gamma"),
    (lambda: AdaptiveFuzzyController(paper_basis(), FuzzyConfig(lo=1.0, hi=1.0)), "lo"),
    (lambda: AdaptiveFuzzyController(paper_basis(), FuzzyConfig(delta=0.0)), "delta"),
    (lambda: AdaptiveFuzzyController(paper_basis(), FuzzyConfig(theta0=20.0)), "theta0"),
    (lambda: AdaptiveFuzzyController(paper_basis(), FuzzyConfig(), theta0=np.zeros(7)), "theta0"),
    (lambda: RobustAdaptiveTerm(RobustConfig(eps0=-1.0)), "eps0"),
    (lambda: RobustAdaptiveTerm(RobustConfig(gamma=-3.0)), "gamma"),
    (lambda: RobustAdaptiveTerm(RobustConfig(theta_s0=11.0)), "theta_s0"),
    (lambda: SquareWaveReference(SquareWave(wn=0.0)), "wn"),
    (lambda: sliding_gain_matrix(np.eye(2), np.eye(2), np.eye(4), phi_g0=0.0), "phi_g0"),
])
def test_bad_parameters_name_the_field(make, field):
    with pytest.raises(InputError, match=field):
        make()


def test_tustin_maps_the_observer_poles_and_holds_a_ramp():
    """The bilinear map's poles are z = (1 + s h/2) / (1 - s h/2) of the continuous ones; driven by a ramp e1 = r k h
    the Tustin observer settles where the continuous one does (e1_hat = e1, e2_hat = r: the observer's steady response
    to a ramp has no error, its error system being type 2), and the block steps it so."""
    from afofc_drake.laws.observer import continuous_poles, observer_matrices, tustin, tustin_pole, tustin_system
    eps, h = 0.002, 0.001
    A, B = observer_matrices(np.eye(1), np.eye(1), eps)
    Ad, _ = tustin(A, B, h)
    expected = sorted(tustin_pole(s, h) for s in continuous_poles(1.0, 1.0, eps))
    np.testing.assert_allclose(sorted(np.linalg.eigvals(Ad), key=lambda z: (z.real, z.imag)),
                               sorted(expected, key=lambda z: (z.real, z.imag)), rtol=0, atol=1e-12)
    Az, Bz, C, D = tustin_system(A, B, h)
    r, z = 0.3, np.zeros(2)
    for k in range(2000):
        u = np.array([r * k * h])
        x = C @ z + D @ u
        z = Az @ z + Bz @ u
    np.testing.assert_allclose(x, [r * 1999 * h, r], rtol=0, atol=1e-9)
    # the block: Drake's LinearSystem with these matrices, its output the estimate (zero state: e_hat[-1] = 0)
    dut = HighGainObserver(ObserverConfig(eps=eps, H1=[1.0], H2=[1.0], discretisation="tustin"), 1, sample_period=h)
    linear = dut.GetSubsystemByName("eq13")
    for got, want in zip((linear.A(), linear.B(), linear.C(), linear.D()), (Az, Bz, C, D)):
        np.testing.assert_array_equal(got, want)
    context = dut.CreateDefaultContext()
    dut.get_input_port().FixValue(context, [0.01])
    np.testing.assert_allclose(dut.get_output_port().Eval(context), D @ [0.01], rtol=0, atol=1e-15)


def test_tustin_velocity_passes_no_alternating_noise_zoh_does():
    """The velocity row of the Tustin step has a zero at z = -1: a reading that alternates by one count every tick
    gives e2_hat -> 0, while the exact ZOH step at eps = h turns it into a velocity of the order count / h."""
    from afofc_drake.laws.observer import observer_matrices, tustin_system
    eps = h = 0.001
    count = 2 * np.pi / 2**17
    A, B = observer_matrices(np.eye(1), np.eye(1), eps)
    Az, Bz, C, D = tustin_system(A, B, h)
    zoh = HighGainObserver(ObserverConfig(eps=eps, H1=[1.0], H2=[1.0]), 1, sample_period=h)
    Ad, Bd = zoh.Ad, zoh.Bd
    z, x = np.zeros(2), np.zeros(2)
    tail_t, tail_z = [], []
    for k in range(400):
        u = np.array([count * (k % 2)])
        y = C @ z + D @ u
        z = Az @ z + Bz @ u
        x = Ad @ x + Bd @ u
        if k >= 300:
            tail_t.append(abs(y[1]))
            tail_z.append(abs(x[1]))
    assert max(tail_t) < 1e-9
    assert min(tail_z) > 0.1 * count / h


def test_observer_discretisation_is_checked():
    with pytest.raises(InputError, match="observer.discretisation"):
        ObserverConfig(eps=0.01, discretisation="euler").validate(CheckContext(prefix="observer", num_joints=2))


@pytest.mark.parametrize("sample_period", [0.0, 0.001])
def test_observer_initial_estimate_is_its_state_and_a_wrong_length_is_refused(sample_period):
    with pytest.raises(InputError, match="e_hat0 must have 4 entries"):
        HighGainObserver(ObserverConfig(eps=0.01), 2, [0.1, 0.2, 0.3], sample_period=sample_period)
    e_hat0 = [0.1, -0.2, 0.3, -0.4]
    observer = HighGainObserver(ObserverConfig(eps=0.01), 2, e_hat0, sample_period=sample_period)
    context = observer.CreateDefaultContext()
    state = context.get_continuous_state_vector() if sample_period == 0 else context.get_discrete_state(0)
    np.testing.assert_array_equal(state.CopyToVector(), e_hat0)  # zoh: z = e_hat[k-1], e_hat[-1] = e_hat0
