"""``controller: !Fuzzy``: the paper's adaptive fuzzy controller with the robust term (state or output feedback).

    e  = (q_d - q, q_d' - q') or e_hat            (slot.add_error_source)
    s  = phi_g0 B^T P e                           eq. (8)
    x  = (q, q_d' - e2)                           (q, q') or (q, v_hat)
    tau = K clip(B tau_d(x) + tau_s(s), -S_j, S_j)   K: diag(k), or M(q_c) / M_ref under per_unit_mass_matrix, q_c the
                                                     reference's centre (posture: reference, M(q_d(t)) / M_ref)
    S_j = min(b_j S1 + S2, effort_limit_j / K_jj)      (the budget capped by the joint's effort limit)
    B = diag(b), b_j >= 1 with joint j's Gd / b_j: a wider fuzzy box where the joint's load needs it

Fused (``fused: true``, the default), all of it is one Python block, ``controller_law``, and Theta and theta_s are the
states of the C++ blocks ``fuzzy_controller`` and ``robust_term``; sampled (h > 0) under output feedback, the
observer's step (eq. 13) is in that one call too and one ZeroOrderHold, ``controller_state``, holds (e_hat, Theta,
theta_s): one event a tick for the whole controller, the same numbers (``_add_observed``); as blocks of their own
(``fused: false``):
``sliding_gain``, ``fuzzy_input_signals`` and ``fuzzy_input``, ``fuzzy_controller``, [``fuzzy_budget``],
``robust_term``, ``torque_sum``, ``saturation``, [``joint_scale``], with the same numbers.
"""

# No `from __future__ import annotations`: pydrake's YAML reader needs real types in the configs.

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, Demultiplexer, MatrixGain, Saturation

from afofc_drake.diagrams.concatenation import add_concatenation, add_split
from afofc_drake.diagrams.controllers.fuzzy_scale import (
    JointScaleConfig,
    add_following_scale,
    joint_scale,
    scale_at_start,
    scale_posture,
)
from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs, add_velocity_from_error
from afofc_drake.diagrams.references import reference_envelope
from afofc_drake.laws.adaptation import constant_columns, lyapunov_P, warm_consequents
from afofc_drake.laws.fuzzy import make_rule_base
from afofc_drake.laws.joint_scale import (
    adaptation_gains,
    budget_factor,
    effort_cap,
    joint_load,
    mass_matrix_scale_load,
)
from afofc_drake.laws.kernel_records import observer_record
from afofc_drake.models.robots import gravity_at, joint_damping, mass_matrix_at, payload_body, point_mass_gravity
from afofc_drake.systems import AdaptiveFuzzyController, RobustAdaptiveTerm
from afofc_drake.systems.controller_law import ControllerLaw
from afofc_drake.systems.fuzzy_law import FuzzyConfig
from afofc_drake.systems.high_gain_observer import sampled_observer
from afofc_drake.systems.law_with_state import add_state_hold
from afofc_drake.systems.observed_controller_law import ObservedControllerLaw, held_initial
from afofc_drake.systems.parameter_monitor import ParameterMonitor
from afofc_drake.systems.robust_law import RobustConfig
from afofc_drake.systems.sliding_gain import sliding_gain_matrix
from afofc_drake.validation import (
    CheckContext,
    InputError,
    require_per_joint,
    require_positive,
)


@dataclasses.dataclass
class GainsConfig:
    """The error dynamics' gains and the Lyapunov weight: e' = A e + B (...), A^T P + P A = -Q (eqs. 4-8)."""

    KP: list[float] = dataclasses.field(default_factory=lambda: [150.0, 150.0])  # [1/s^2] diagonal of KP
    KD: list[float] = dataclasses.field(default_factory=lambda: [120.0, 120.0])  # [1/s] diagonal of KD
    Q: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0, 1.0, 1.0])  # [-] diagonal of Q (2n)
    phi_g0: float = 1.0  # [1/(kg m^2)] known bound standing in for M^-1 (Assumption 2); 1 = model-free

    def validate(self, context: CheckContext) -> None:
        """One entry per joint (2n for Q), positive, and Q, KP, KD giving a Lyapunov P."""
        n = context.num_joints
        require_per_joint(context.field("KP"), self.KP, n)
        require_per_joint(context.field("KD"), self.KD, n)
        if len(self.Q) != 2 * n:
            raise InputError(f"{context.field('Q')} must have {2 * n} entries (2 per joint), 2 (every position "
                             f"weight, every velocity weight) or 1, got {len(self.Q)}")
        for name in ("KP", "KD", "Q"):
            require_positive(context.field(name), getattr(self, name))
        require_positive(context.field("phi_g0"), self.phi_g0)
        lyapunov_P(np.diag(self.KP), np.diag(self.KD), np.diag(self.Q))


@dataclasses.dataclass
class Fuzzy:
    """``controller: !Fuzzy {gains, fuzzy, robust, joint_scale}``: the paper's controller (the default).

    Its defaults are the paper's Section V values. Under output feedback it reads the loop's observer
    (``observer:``, shared by every controller of that loop).
    """

    gains: GainsConfig = dataclasses.field(default_factory=GainsConfig)
    fuzzy: FuzzyConfig = dataclasses.field(default_factory=FuzzyConfig)
    robust: RobustConfig = dataclasses.field(default_factory=RobustConfig)
    joint_scale: JointScaleConfig = dataclasses.field(default_factory=JointScaleConfig)
    # Theta and theta_s are then the states of ``fuzzy_controller`` and ``robust_term`` (C++ holds); false builds
    # AdaptiveFuzzyController, RobustAdaptiveTerm and the MatrixGains around them, to inspect each; the same numbers
    fused: bool = True  # true: one Python block (controller_law) for s, x, both laws and the torque; false: a block each

    # Per-joint lists (dotted, below the variant) whose single entry applies to every joint; gains.Q is 2n long.
    PER_JOINT = ("gains.KP", "gains.KD", "joint_scale.values")

    def validate(self, context: CheckContext) -> None:
        for name in ("gains", "fuzzy", "robust", "joint_scale"):
            getattr(self, name).validate(context.at(name))


def budget_gravity(kind: JointScaleConfig, plant: MultibodyPlant, q) -> np.ndarray:
    """[N m] the gravity a budget holds at q: the file's, plus ``rated_payload`` at its link where one is given."""
    gravity = gravity_at(plant, q)
    if kind.rated_payload == 0:
        return gravity
    return gravity + point_mass_gravity(plant, q, payload_body(plant, kind.rated_payload_body), kind.rated_payload)


def joint_budget_factor(config: Fuzzy, inputs: ControllerInputs, scale: np.ndarray) -> np.ndarray:
    """b (n) >= 1 under the ``per_unit_*`` scales (``laws.joint_scale.budget_factor``, the load from the URDF along
    the reference); ones otherwise. ``scale``: ``joint_scale``'s k (n), or K (n x n) under ``per_unit_mass_matrix``."""
    kind = config.joint_scale
    if not kind.source.startswith("per_unit") or (kind.load_margin == 0 and kind.effort_margin == 0):
        return np.ones(inputs.num_joints)
    envelope = reference_envelope(inputs.reference, inputs.plant_config)
    corners = (envelope.q_min, inputs.home, envelope.q_max)  # the reference's range, every joint at once
    mass = mass_matrix_at(inputs.plant, scale_posture(inputs))
    holding = [budget_gravity(kind, inputs.plant, q) for q in corners]
    if kind.source == "per_unit_mass_matrix":  # the load in u = K^-1 tau, against the unscaled budget (k = 1)
        load = mass_matrix_scale_load(scale, mass, holding,
                                      joint_damping(inputs.plant), envelope.peak_velocity, envelope.peak_acceleration)
        return budget_factor(load, np.ones(inputs.num_joints), config.fuzzy.torque_bound(),
                             config.robust.torque_bound(), kind.load_margin)
    gravity = np.max(np.abs(holding), axis=0)
    load = joint_load(np.diag(mass), gravity, joint_damping(inputs.plant), envelope.peak_velocity,
                      envelope.peak_acceleration)
    return budget_factor(load, scale, config.fuzzy.torque_bound(), config.robust.torque_bound(), kind.load_margin,
                         inputs.effort_limits, kind.effort_margin)


def add_fuzzy_controller(*, config: Fuzzy, builder: DiagramBuilder, inputs: ControllerInputs) -> ControllerOutputs:
    """The adaptive fuzzy controller with the robust term and the bound S = S1 + S2 (eq. 17)."""
    n = inputs.num_joints
    add = builder.AddNamedSystem
    observed = folds_observer(config, inputs)
    e_port = None if observed else inputs.e

    g = config.gains
    sliding = sliding_gain_matrix(np.diag(g.KP), np.diag(g.KD), np.diag(g.Q), g.phi_g0)  # s = S e (eq. 8)

    # Position sets centred on the home posture (the paper's arm: home = 0).
    basis = make_rule_base(config.fuzzy.rule_base, n, inputs.home)
    h = inputs.sample_period  # 0: continuous; > 0: discrete Theta and theta_s, one step a tick
    scale_matrix = joint_scale(config.joint_scale, inputs)  # k (n), or K (n x n) under per_unit_mass_matrix
    k = np.diag(scale_matrix) if scale_matrix.ndim == 2 else scale_matrix
    b = joint_budget_factor(config, inputs, scale_matrix)  # ones but where a joint's load needs a wider box
    gamma = adaptation_gains(config.fuzzy.gamma, b, config.fuzzy.rate_follows_budget)
    # S_j = b_j S1 + S2 (eq. 17, with joint j's fuzzy box b_j times wider), and each joint's budget k_j S_j
    # capped by its effort limit: S_j = min(b_j S1 + S2, limit_j / K_jj) before the scale.
    bounds = b * config.fuzzy.torque_bound() + config.robust.torque_bound()
    per_joint = np.minimum(bounds, effort_cap(scale_matrix, inputs.effort_limits))
    gain = scale_matrix if scale_matrix.ndim == 2 else np.diag(k)
    scaled = not np.array_equal(gain, np.eye(n))
    follows = config.joint_scale.posture == "reference"  # K(q_d) after the law, which then gives u unscaled
    warm = warm_theta(config, inputs, scale_at_start(config.joint_scale, inputs, scale_matrix), b) \
        if config.fuzzy.warm_start else None
    parts = {"builder": builder, "n": n, "basis": basis, "b": b, "per_joint": per_joint,
             "gain": gain if scaled and not follows else None, "warm": warm}
    if observed:
        tau, theta, signals, held = _add_observed(config, inputs, sliding, gamma, h, **parts)
        e_port = signals.pop("e_used")
    elif config.fused:
        tau, theta, signals, held = _add_fused(config, inputs, sliding, gamma, h, **parts)
    else:
        tau, theta, signals, held = _add_blocks(config, inputs, sliding, h, **parts)
    monitor = add("theta_monitor", ParameterMonitor(basis.num_rules * n))
    builder.Connect(theta, monitor.get_input_port())
    signals = {"e_used": e_port, **signals, "theta_summary": monitor.get_output_port()}
    # The largest |tau_j| the controller can command: sum_i |K_ji| S_i, within the effort limit where it has one
    # (K following the reference: the largest over the reference's range, every joint at once).
    if follows:
        tau, gains = add_following_scale(config=config.joint_scale, builder=builder, inputs=inputs, u=tau)
        bound = np.minimum(np.max([np.abs(K) @ per_joint for K in gains], axis=0), inputs.effort_limits)
    elif scale_matrix.ndim == 2:
        bound = np.minimum(np.abs(gain) @ per_joint, inputs.effort_limits)
    else:
        bound = per_joint * k
    return ControllerOutputs(tau, bound, signals, held)


def folds_observer(config: Fuzzy, inputs: ControllerInputs) -> bool:
    """Sampled, fused and under output feedback (the loop's observer not built yet), the observer's step is the
    controller's own call (``_add_observed``): one event a tick for the whole controller."""
    return config.fused and inputs.sample_period > 0 and inputs.feedback == "output" and not inputs.error.built


def _theta0(config: Fuzzy, basis, n: int, warm=None) -> np.ndarray:
    """Theta(0): theta0 everywhere, or under ``warm_start`` joint j's column all ``warm[j]``."""
    return np.full(basis.num_rules * n, config.fuzzy.theta0) if warm is None else constant_columns(warm, basis.num_rules)


def warm_theta(config: Fuzzy, inputs: ControllerInputs, scale, b) -> np.ndarray:
    """c (n) [N m] under ``fuzzy.warm_start`` (``laws.adaptation.warm_consequents``): the first torque
    K(q_home) clip(b c) is G(q_home), the torque that holds the arm at home (where it and the reference start at
    rest), within the box; ``scale`` is K (n x n) or k (n) where the run starts (``scale_at_start``)."""
    holding = gravity_at(inputs.plant, inputs.home)
    u = np.linalg.solve(scale, holding) if np.ndim(scale) == 2 else holding / scale
    return warm_consequents(u, b, config.fuzzy.lo, config.fuzzy.hi)


def _add_fused(config: Fuzzy, inputs: ControllerInputs, sliding, gamma, h, *, builder, n, basis, b, per_joint, gain,
               warm):
    """``controller_law`` (``ControllerLaw``: s = S e, x, both laws and tau = K clip(b tau_d + tau_s, -S, S), one
    Python call), ``controller_split`` (tau, tau_d, tau_s, x, the two rates; a Demultiplexer, sampled a Selector)
    and the states: ``fuzzy_controller`` (Theta, R n) and ``robust_term`` (theta_s, 1), each an ``Integrator`` of its rate, or
    sampled (h > 0) a ``ZeroOrderHold`` of its next value."""
    law = builder.AddNamedSystem("controller_law", ControllerLaw(
        basis=basis, fuzzy=config.fuzzy, robust=config.robust, num_joints=n, sliding=sliding, gamma=gamma, budget=b,
        limit=per_joint, scale=gain, sample_period=h))
    R = basis.num_rules
    sizes = [n, n, n, 2 * n, R * n, 1]
    # Sampled, a Selector (``concatenation.add_split``); continuous, each evaluation changes the state anyway, and
    # the Demultiplexer copies its parts whole.
    split = add_split(builder=builder, name="controller_split", sizes=sizes) if h > 0 else \
        builder.AddNamedSystem("controller_split", Demultiplexer(sizes))
    builder.Connect(law.get_output_port(), split.get_input_port())
    builder.Connect(inputs.e, law.GetInputPort("e"))
    builder.Connect(inputs.q, law.GetInputPort("q"))
    builder.Connect(inputs.x_desired, law.GetInputPort("x_desired"))
    held, states = {}, {}
    for name, port, index, initial in (("fuzzy_controller", "theta", 4, _theta0(config, basis, n, warm)),
                                       ("robust_term", "theta_s", 5, [config.robust.theta_s0])):
        state, initial_values = add_state_hold(builder=builder, name=name, initial=initial, sample_period=h)
        held.update(initial_values)
        builder.Connect(split.get_output_port(index), state.get_input_port())
        builder.Connect(state.get_output_port(), law.GetInputPort(port))
        states[port] = state.get_output_port()
    signals = {"fuzzy_input": split.get_output_port(3), "tau_d": split.get_output_port(1),
               "tau_s": split.get_output_port(2), "theta_s": states["theta_s"]}
    return split.get_output_port(0), states["theta"], signals, held


def _add_observed(config: Fuzzy, inputs: ControllerInputs, sliding, gamma, h, *, builder, n, basis, b, per_joint,
                  gain, warm):
    """The sampled output-feedback form, one event a tick for the whole controller: ``controller_law``
    (``ObservedControllerLaw``: the observer's step, eq. 13, then what ``ControllerLaw`` computes, one Python call),
    ``controller_inputs`` (a Selector concatenating q, x_desired and the held output: the law's one input, one Eval a tick),
    ``controller_state`` (one ZeroOrderHold of the law's whole output, which holds the next (Theta, theta_s, z): no
    split a tick), ``controller_split`` (a Selector of tau, tau_d, tau_s, x: tau every tick, the rest at the log
    period), ``controller_estimate`` (e_hat) and ``controller_signals`` (the held Theta and theta_s), Selectors read
    by the loggers.
    The loop then has no ``observer``, ``position_error`` or holds of its own for them: the same numbers to the last
    bit."""
    A, B, C, D, z0 = sampled_observer(inputs.error.observer, n, h)
    law = builder.AddNamedSystem("controller_law", ObservedControllerLaw(
        basis=basis, fuzzy=config.fuzzy, robust=config.robust, num_joints=n, sliding=sliding, gamma=gamma, budget=b,
        limit=per_joint, scale=gain, sample_period=h, observer=observer_record(A, B, C, D)))
    R = basis.num_rules
    size = 9 * n + R * n + 1  # (tau, tau_d, tau_s, x, Theta_next, theta_s_next, e_hat, z_next)
    split = add_split(builder=builder, name="controller_split", sizes=[n, n, n, 2 * n], size=size)
    e_hat = add_split(builder=builder, name="controller_estimate", sizes=[2 * n], at=5 * n + R * n + 1, size=size)
    builder.Connect(law.get_output_port(), split.get_input_port())
    signals = add_concatenation(builder=builder, name="controller_inputs", sizes=[n, 2 * n, size])
    builder.Connect(inputs.q, signals.get_input_port(0))
    builder.Connect(inputs.x_desired, signals.get_input_port(1))
    builder.Connect(signals.get_output_port(), law.GetInputPort("signals"))
    initial = held_initial(n, z0, _theta0(config, basis, n, warm), config.robust.theta_s0)
    state, initial_values = add_state_hold(builder=builder, name="controller_state", initial=initial, sample_period=h)
    builder.Connect(law.get_output_port(), state.get_input_port())
    builder.Connect(state.get_output_port(), signals.get_input_port(2))
    parts = add_split(builder=builder, name="controller_signals", sizes=[R * n, 1], at=5 * n,
                      size=size)  # the held Theta, theta_s
    builder.Connect(law.get_output_port(), e_hat.get_input_port())
    builder.Connect(state.get_output_port(), parts.get_input_port(0))
    signals = {"e_used": e_hat.get_output_port(0), "fuzzy_input": split.get_output_port(3),
               "tau_d": split.get_output_port(1), "tau_s": split.get_output_port(2), "theta_s": parts.get_output_port(1)}
    return split.get_output_port(0), parts.get_output_port(0), signals, initial_values


def _add_blocks(config: Fuzzy, inputs: ControllerInputs, sliding, h, *, builder, n, basis, b, per_joint, gain,
                warm):
    """The same controller as blocks of their own: ``sliding_gain`` (MatrixGain), ``fuzzy_input_signals`` and
    ``fuzzy_input`` (x = (q, q_d' - e2): (q, q') under state feedback, (q, v_hat) under output feedback),
    ``fuzzy_controller`` (``AdaptiveFuzzyController``), ``robust_term`` (``RobustAdaptiveTerm``), ``torque_sum``,
    [``fuzzy_budget``], ``saturation``, [``joint_scale``]."""
    add = builder.AddNamedSystem
    s = add("sliding_gain", MatrixGain(sliding))
    builder.Connect(inputs.e, s.get_input_port())
    s = s.get_output_port()
    x = add_velocity_from_error(builder=builder, inputs=inputs, name="fuzzy_input", signals_name="fuzzy_input_signals")
    controller = add("fuzzy_controller", AdaptiveFuzzyController(
        basis, config.fuzzy, n, theta0=_theta0(config, basis, n, warm), sample_period=h,
        gain_scale=None if np.all(b == 1.0) else 1.0 / b))
    robust = add("robust_term", RobustAdaptiveTerm(config.robust, n, sample_period=h))
    builder.Connect(x, controller.GetInputPort("x"))
    builder.Connect(s, controller.GetInputPort("s"))
    builder.Connect(s, robust.GetInputPort("s"))
    torque_sum = add("torque_sum", Adder(2, n))
    tau_d = controller.GetOutputPort("tau_d")
    if not np.all(b == 1.0):
        budget = add("fuzzy_budget", MatrixGain(np.diag(b)))
        builder.Connect(tau_d, budget.get_input_port())
        tau_d = budget.get_output_port()
    builder.Connect(tau_d, torque_sum.get_input_port(0))
    builder.Connect(robust.GetOutputPort("tau_s"), torque_sum.get_input_port(1))
    saturation = add("saturation", Saturation(-per_joint, per_joint))
    builder.Connect(torque_sum.get_output_port(), saturation.get_input_port())
    tau = saturation.get_output_port()
    if gain is not None:
        scale = add("joint_scale", MatrixGain(gain))
        builder.Connect(tau, scale.get_input_port())
        tau = scale.get_output_port()
    signals = {"fuzzy_input": x, "tau_d": controller.GetOutputPort("tau_d"), "tau_s": robust.GetOutputPort("tau_s"),
               "theta_s": robust.GetOutputPort("theta_s")}
    return tau, controller.GetOutputPort("theta"), signals, {}


