"""Every part's ``*Config``: small typed dataclasses, units in comments, read by ``yaml_load_typed``.

Each part's builder takes its own slice (``add_plant(builder, scenario.plant)``, ``HighGainObserver(
scenario.observer, n)``, ...), as in Drake's ``examples/hardware_sim``. The defaults are the paper's
Section V values. A config's ``validate`` checks what it can know alone; checks that need the joint
count or several sections live in ``validate_scenario``.
"""

import dataclasses

import numpy as np
from pydrake.systems.analysis import SimulatorConfig

from afofc_drake.laws.adaptation import box_bound, check_box
from afofc_drake.laws.fuzzy import RULE_BASES
from afofc_drake.validation import InputError, require_finite, require_positive, require_positive_definite


@dataclasses.dataclass
class ReferenceConfig:
    period: float = 8.0  # [s] square-wave period: offset + amplitude on [0, T/2), offset - amplitude on [T/2, T)
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [rad] per joint
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [rad] home posture, per joint
    wn: float = 2.0  # [rad/s] natural frequency of the critically damped filter

    def validate(self, num_joints: int | None = None) -> None:
        require_positive("reference.period", self.period)
        require_positive("reference.wn", self.wn)
        require_positive("reference.amplitude", self.amplitude)
        require_finite("reference.offset", self.offset)
        if num_joints is not None:
            for name in ("amplitude", "offset"):
                size = len(getattr(self, name))
                if size != num_joints:
                    raise InputError(f"reference.{name} must have {num_joints} entries (one per joint), got {size}")


@dataclasses.dataclass
class ObserverConfig:
    eps: float = 0.01  # [s] observer time scale; poles scale like 1/eps
    H1: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [-] diagonal of H1 (one per joint)
    H2: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0])  # [-] diagonal of H2

    def validate(self, num_joints: int) -> None:
        require_positive("observer.eps", self.eps)
        for name in ("H1", "H2"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape not in ((num_joints,), (num_joints, num_joints)):
                raise InputError(f"observer.{name} must have {num_joints} diagonal entries (or be "
                                 f"{num_joints}x{num_joints}), got shape {value.shape}")
            require_positive_definite(f"observer.{name}", value)

    def matrices(self, num_joints: int) -> tuple[np.ndarray, np.ndarray]:
        self.validate(num_joints)
        as_matrix = lambda v: np.diag(v) if np.ndim(v) == 1 else np.asarray(v, dtype=float)
        return as_matrix(np.asarray(self.H1, dtype=float)), as_matrix(np.asarray(self.H2, dtype=float))


@dataclasses.dataclass
class FuzzyConfig:
    gamma: float = 3000.0  # [-] adaptation gain Gd (Theta' = Proj(Gd xi s^T))
    lo: float = -10.0  # [N m] lower bound of every consequent
    hi: float = 10.0  # [N m] upper bound of every consequent
    delta: float = 0.1  # [N m] projection boundary width
    theta0: float = 0.0  # [N m] initial value of every consequent
    rule_base: str = "full"  # "full": the paper's 5^(2n) grid; "per_joint": 25 rules a joint (see PerJointBasis)

    def validate(self) -> None:
        require_positive("fuzzy.gamma", self.gamma)
        check_box("fuzzy", self.lo, self.hi, self.delta, "theta0", self.theta0)
        if self.rule_base not in RULE_BASES:  # the rule limit needs the joint count: fuzzy.check_rule_base
            raise InputError(f"fuzzy.rule_base must be one of {RULE_BASES}, got {self.rule_base!r}")

    def torque_bound(self) -> float:
        """S1 >= max |tau_d|: xi sums to one, so |tau_d| <= max |Theta| <= max(|lo|, |hi|) + delta."""
        return box_bound(self.lo, self.hi, self.delta)


@dataclasses.dataclass
class RobustConfig:
    gamma: float = 3000.0  # [-] adaptation gain Gs
    eps0: float = 0.001  # [-] width of tanh(s / eps0), same unit as s
    lo: float = -10.0  # [N m] lower bound of theta_s
    hi: float = 10.0  # [N m] upper bound of theta_s
    delta: float = 0.1  # [N m] projection boundary width
    theta_s0: float = 0.0  # [N m] initial theta_s

    def validate(self) -> None:
        require_positive("robust.gamma", self.gamma)
        require_positive("robust.eps0", self.eps0)
        check_box("robust", self.lo, self.hi, self.delta, "theta_s0", self.theta_s0)

    def torque_bound(self) -> float:
        """S2 >= max |tau_s| = max |theta_s| (|tanh| < 1)."""
        return box_bound(self.lo, self.hi, self.delta)


@dataclasses.dataclass
class GainsConfig:
    KP: list[float] = dataclasses.field(default_factory=lambda: [150.0, 150.0])  # [1/s^2] diagonal of KP
    KD: list[float] = dataclasses.field(default_factory=lambda: [120.0, 120.0])  # [1/s] diagonal of KD
    Q: list[float] = dataclasses.field(default_factory=lambda: [1.0, 1.0, 1.0, 1.0])  # [-] diagonal of Q (2n)
    phi_g0: float = 1.0  # [1/(kg m^2)] known bound standing in for M^-1 (Assumption 2); 1 = model-free


@dataclasses.dataclass
class DisturbanceConfig:
    kind: str = "none"  # "none", "constant" or "sinusoid": d in M q'' + C q' + G = tau + d
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])  # [N m] per joint
    frequency: float = 1.0  # [rad/s] sinusoid only
    phase: float = 0.0  # [rad] sinusoid only


@dataclasses.dataclass
class EncoderConfig:
    counts_per_rev: int = 0  # [counts/rev] quantisation of the measured q; 0 = none
    noise_std: float = 0.0  # [rad] standard deviation of additive Gaussian noise; 0 = none
    seed: int = 0  # noise seed
    sample_period: float = 0.001  # [s] encoder sampling when quantisation, noise or delay is on
    delay_samples: int = 0  # [samples] the controller reads each reading this many samples late; 0 = none

    @property
    def ideal(self) -> bool:
        return self.counts_per_rev == 0 and self.noise_std == 0.0 and self.delay_samples == 0


@dataclasses.dataclass
class FrictionConfig:
    """Joint friction the plant has and no controller models: tau_f = -(viscous v + coulomb tanh(v / velocity_scale)),
    added to the torque the plant receives (``laws.friction``). Empty lists: none."""

    viscous: list[float] = dataclasses.field(default_factory=list)  # [N m s/rad] per joint
    coulomb: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint
    velocity_scale: float = 0.01  # [rad/s] the tanh's width: Coulomb friction smoothed below this speed

    @property
    def active(self) -> bool:
        return bool(self.viscous) or bool(self.coulomb)


@dataclasses.dataclass
class PayloadConfig:
    """A point mass added to the last link while the arm moves: the plant changes at ``at_time``, no controller
    is told."""

    mass: float = 0.0  # [kg] 0 = none
    at_time: float = 4.0  # [s] when it is added
    offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # [m] in the last link's frame


# [kg m^2] the inertia the per-unit gains were tuned for: the UR5's largest M_ii at its home posture (shoulder
# lift, M_22 at (0, -1.57, 1.57, -1.57, -1.57, 0)). Gains, boxes and budget under ``per_unit_inertia`` read as
# "per this much joint inertia".
UR5_REFERENCE_INERTIA = 2.62


@dataclasses.dataclass
class JointScaleConfig:
    """Per-joint scale k_j of the fuzzy controller's torque: tau = diag(k) clip(tau_d + tau_s, -S_j, S_j).

    Equivalent to scaling joint j's adaptation gains Gd, Gs, its boxes and its budget S by k_j (the
    laws are linear in Theta, so Theta_j = k_j Theta~_j). It is model knowledge taken from the URDF:

    - ``home_inertia``: k_j = M_jj(q_home) / max_i M_ii(q_home), in (0, 1], relative to the arm itself;
    - ``per_unit_inertia``: k_j = M_jj(q_home) / ``reference_inertia``, so that the gains, boxes and budget
      are per unit of joint inertia and carry from arm to arm (the default reference is the UR5's). A joint
      whose load (gravity over the reference's range, its damping at the peak velocity, M_jj at the peak
      acceleration) is large per unit of inertia gets a fuzzy box b_j >= 1 times wider, with its adaptation
      gain / b_j, so that its budget covers ``load_margin`` x that load without stiffer adaptation
      (``laws.joint_scale.budget_factor``);
    - ``listed``: ``values``.

    In the Lyapunov argument the plant's input matrix becomes M^-1 diag(k), and phi_g0 bounds that instead
    of M^-1 (Assumption 2): with k from the home inertia, M^-1 diag(k) is close to a multiple of I near home,
    which is what the scalar phi_g0 assumes.
    """

    source: str = "none"  # "none" (k = 1), "home_inertia", "per_unit_inertia" or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [-] k_j per joint, for "listed"
    reference_inertia: float = UR5_REFERENCE_INERTIA  # [kg m^2] M_ref, for "per_unit_inertia"
    load_margin: float = 2.0  # [-] a joint's budget covers its load this many times, for "per_unit_inertia"


@dataclasses.dataclass
class ActuationConfig:
    """An actuator limit between the controller and the plant (the controller's own bound S is separate)."""

    limit: str = "none"  # "none", "urdf" (the model file's effort limits), "declared" (those it declares) or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint, for "listed"


@dataclasses.dataclass
class ComputedTorqueConfig:
    """The computed-torque baseline (eq. 4) on Drake's InverseDynamicsController; gains are gains.KP, KD."""

    model_mass_scale: float = 1.0  # [-] the controller's model: every link's mass (and inertia) x this; 1 = exact


@dataclasses.dataclass
class SlotineLiConfig:
    """The Slotine-Li adaptive baseline (any arm): tau = Y p_hat + K s, s = e2 + Lambda e1, p the 10 inertial
    parameters of every link (Pinocchio's regressor)."""

    Lambda: list[float] = dataclasses.field(default_factory=lambda: [10.0, 10.0])  # [1/s] per joint
    K: list[float] = dataclasses.field(default_factory=lambda: [400.0, 400.0])  # [N m s/rad] per joint
    gamma: list[float] = dataclasses.field(default_factory=lambda: [50.0, 50.0])  # adaptation gain of each link's 10
    model_mass_scale: float = 1.0  # [-] initial estimates p_hat(0) = the plant's parameters x this


@dataclasses.dataclass
class SamplingConfig:
    """The controller as a sampled-data system: every ``period`` the encoder samples q (under state
    feedback q' too), the reference, the observer (both exact ZOH steps), Theta and theta_s take one
    discrete step, and the torque is held until the next tick. The plant stays continuous."""

    period: float = 0.0  # [s] 0 = the continuous controller


def default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=0.01, accuracy=1e-4)


