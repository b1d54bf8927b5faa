"""The fuzzy controller's torque scale K (``controller.joint_scale``): its config, where it reads the arm, K itself
(per joint, or the mass matrix), and the scale that follows the reference (``posture: reference``)."""

# No `from __future__ import annotations`: pydrake's YAML reader needs real types in the configs.

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs
from afofc_drake.diagrams.posture_scale import add_posture_scale, posture_model, posture_scale_at
from afofc_drake.diagrams.references import reference_centre, reference_envelope
from afofc_drake.diagrams.references.common import check_payload_link
from afofc_drake.laws.joint_scale import impedance_inertia, per_unit_inertia_scale, per_unit_mass_matrix_scale
from afofc_drake.models.robots import joint_damping, mass_matrix_at
from afofc_drake.validation import (
    CheckContext,
    InputError,
    require_listed_values,
    require_nonnegative,
    require_positive,
)

JOINT_SCALE_SOURCES = ("none", "home_inertia", "per_unit_inertia", "per_unit_inverse_inertia", "per_unit_mass_matrix",
                       "per_unit_effort", "listed")
JOINT_SCALE_POSTURES = ("centre", "reference")
UR5_REFERENCE_EFFORT = 150.0  # [N m] the effort limit of the UR5's joint with k = 1 (shoulder lift)


# [kg m^2] the inertia the per-unit gains were tuned for: the UR5's largest M_ii at its home posture (shoulder
# lift, M_22 at (0, -1.57, 1.57, -1.57, -1.57, 0)). Gains, boxes and budget under ``per_unit_inertia`` read as
# "per this much joint inertia".
UR5_REFERENCE_INERTIA = 2.62


@dataclasses.dataclass
class JointScaleConfig:
    """Per-joint scale k_j of the fuzzy controller's torque: tau = diag(k) clip(tau_d + tau_s, -S_j, S_j).

    Equivalent to scaling joint j's adaptation gains Gd, Gs, its boxes and its budget S by k_j (the
    laws are linear in Theta, so Theta_j = k_j Theta~_j). It is model knowledge taken from the URDF, read at
    q_home = the reference's centre (``scale_posture``: the offset of a square wave, where it starts, or of sines,
    which start at the edge of their range; a spline's start):

    - ``home_inertia``: k_j = M_jj(q_home) / max_i M_ii(q_home), in (0, 1], relative to the arm itself;
    - ``per_unit_inertia``: k_j = M_jj(q_home) / ``reference_inertia``, so that the gains, boxes and budget
      are per unit of joint inertia and carry from arm to arm (the default reference is the UR5's). A joint
      whose load (gravity over the reference's range, its damping at the peak velocity, M_jj at the peak
      acceleration) is large per unit of inertia gets a fuzzy box b_j >= 1 times wider, with its adaptation
      gain / b_j, so that its budget covers ``load_margin`` x that load without stiffer adaptation
      (``laws.joint_scale.budget_factor``);
    - ``per_unit_inverse_inertia``: k_j = 1 / (M(q_home)^-1)_jj / ``reference_inertia``, the inertia joint j
      meets when the other joints are free to move (below M_jj on a coupled arm), with the same budget rule;
    - ``per_unit_mass_matrix``: not a per-joint scale but the matrix K = M(q_home) / ``reference_inertia``
      (tau = K u), so that the plant's input matrix M(q)^-1 K is I / M_ref at home: every joint direction,
      coupled ones included, has the same loop gain (a diagonal k leaves M^-1 diag(k)'s eigenvalues up to 2.6
      times apart on the Panda). Joint j's fuzzy box widens where the load u_j = (K^-1 tau)_j needs it
      (``laws.joint_scale.mass_matrix_scale_load``), its budget is capped at effort_j / K_jj, and the
      actuation's limit clamps what the other joints' u_i add. With ``posture: reference`` K is read at every
      evaluation at the reference's q_d instead (K(q_d) = M(q_d) / M_ref, ``diagrams.posture_scale``; the boxes,
      budgets and caps stay those read at the centre): M(q)^-1 K then stays I / M_ref along the task where M moves
      fast, as on the Panda's nearly coaxial joints 1 and 3;
    - ``per_unit_effort``: k_j = effort_limit_j / ``reference_effort``, with the same budget rule (a joint with
      no effort limit is refused);
    - ``listed``: ``values``.

    ``damping_frequency`` w > 0 makes the inertia scales read M + diag(D) / w for M: a joint whose file declares a
    damping D far above its inertia (D / M_jj above 1e3 1/s on the xArm7's and Z1's last joints, 1.4e4 on the
    xArm7's) is then scaled by the torque its motion at w meets, not by its tiny inertia alone.

    ``rated_payload`` m > 0 makes the per_unit_* budgets hold m at ``rated_payload_body`` too: the gravity in their
    load is G(q) + J(q)^T m g at the reference's corners (``models.robots.point_mass_gravity``), a bound from the arm's
    data sheet in the projection's box, as the paper's bounds are. K, KP, KD, Q and the warm start read the file alone.

    In the Lyapunov argument the plant's input matrix becomes M^-1 K, and phi_g0 bounds that instead
    of M^-1 (Assumption 2): with K from the home inertia, M^-1 K is close to a multiple of I near home
    (equal to it at home under ``per_unit_mass_matrix``), which is what the scalar phi_g0 assumes.
    """

    source: str = "none"  # one of JOINT_SCALE_SOURCES: "none" (k = 1), "home_inertia", "per_unit_*" or "listed"
    values: list[float] = dataclasses.field(default_factory=list)  # [-] k_j per joint, for "listed"
    reference_inertia: float = UR5_REFERENCE_INERTIA  # [kg m^2] M_ref, for the per_unit_*inertia scales
    reference_effort: float = UR5_REFERENCE_EFFORT  # [N m] for "per_unit_effort"
    load_margin: float = 2.0  # [-] a joint's budget covers its load this many times, for the "per_unit_*" scales
    # [rad/s] w: the *inertia scales take M + diag(D) / w, each joint's damping D counted as inertia at w (0: off;
    # laws.joint_scale.impedance_inertia), so that a damping-dominated light joint gets a loop like the others'
    damping_frequency: float = 0.0
    effort_margin: float = 0.0  # [-] ... plus this share of its effort limit (unmodelled disturbance), likewise
    # where per_unit_mass_matrix reads M: "centre", once, at the reference's centre (scale_posture); "reference",
    # at every evaluation, at the reference's q_d (diagrams.posture_scale), so that M(q)^-1 K stays I / M_ref along
    # the task where M moves fast (the Panda's nearly coaxial joints 1 and 3)
    posture: str = "centre"
    # [kg] a point mass at rated_payload_body that the per_unit_* budgets hold besides the file's gravity (x
    # load_margin, as the rest of the load): the arm's rated payload from its data sheet, a bound on what it may
    # grasp, not a load any run is told of. 0: the file alone. The scale K and the warm start read the file alone.
    rated_payload: float = 0.0
    rated_payload_body: str = ""  # the link that holds it: "" = the last link (as ``payload.body``)

    def validate(self, context: CheckContext) -> None:
        if self.source not in JOINT_SCALE_SOURCES:
            raise InputError(f"{context.field('source')} must be one of {JOINT_SCALE_SOURCES}, got {self.source!r}")
        if self.posture not in JOINT_SCALE_POSTURES:
            raise InputError(f"{context.field('posture')} must be one of {JOINT_SCALE_POSTURES}, got "
                             f"{self.posture!r}")
        if self.posture == "reference" and self.source != "per_unit_mass_matrix":
            raise InputError(f"{context.field('posture')}: reference is read with source: per_unit_mass_matrix "
                             f"only (the scale that is M itself), got source {self.source!r}")
        require_listed_values(context, "source", "values", self)
        require_positive(context.field("reference_inertia"), self.reference_inertia)
        require_positive(context.field("reference_effort"), self.reference_effort)
        require_nonnegative(context.field("load_margin"), self.load_margin)
        require_nonnegative(context.field("damping_frequency"), self.damping_frequency)
        require_nonnegative(context.field("effort_margin"), self.effort_margin)
        require_nonnegative(context.field("rated_payload"), self.rated_payload)
        if self.rated_payload and not self.source.startswith("per_unit"):
            raise InputError(f"{context.field('rated_payload')} sizes the budget of the per_unit_* scales, got source "
                             f"{self.source!r}")
        if self.rated_payload_body and context.plant is not None:
            check_payload_link(context.field("rated_payload_body"), context.plant, self.rated_payload_body)
        if self.effort_margin and self.source == "per_unit_mass_matrix":
            raise InputError(f"{context.field('effort_margin')} is not read with source: per_unit_mass_matrix (its "
                             f"budget follows the load K^-1 tau), got {self.effort_margin!r}")
        if self.effort_margin >= 1:
            raise InputError(f"{context.field('effort_margin')} is a share of the effort limit, in [0, 1), got "
                             f"{self.effort_margin!r}")


def scale_posture(inputs: ControllerInputs) -> np.ndarray:
    """[rad] where the scale reads the arm's inertia: the reference's centre (``references.reference_centre``), not
    its start. A square wave starts at its centre; sines start at the edge of their range, and the Panda's mass-matrix
    scale read there capped joint 2's budget (effort / K_22) at 77 against the 74 its path needs before any margin:
    the arm fell (docs: smooth torque, a smooth task)."""
    n = inputs.num_joints
    return np.broadcast_to(reference_centre(inputs.reference, inputs.plant_config), (n,)).astype(float)


def joint_scale(config: JointScaleConfig, inputs: ControllerInputs) -> np.ndarray:
    """k (n) [-]: ones, listed, M_jj(q_home) / max_i M_ii(q_home) or M_jj(q_home) / M_ref, from the plant
    (model knowledge); K (n x n) = M(q_home) / M_ref under ``per_unit_mass_matrix``."""
    if config.source == "listed":
        return np.asarray(config.values, dtype=float)
    if config.source == "none":
        return np.ones(inputs.num_joints)
    if config.source == "per_unit_effort":
        if not np.all(np.isfinite(inputs.effort_limits)):
            raise InputError("controller.joint_scale.source: per_unit_effort needs every joint's effort limit, and "
                             f"the arm declares {inputs.effort_limits.tolist()}")
        return np.asarray(inputs.effort_limits, dtype=float) / config.reference_effort
    mass = impedance_inertia(mass_matrix_at(inputs.plant, scale_posture(inputs)), joint_damping(inputs.plant),
                             config.damping_frequency)
    if config.source == "per_unit_mass_matrix":
        return per_unit_mass_matrix_scale(mass, config.reference_inertia)
    if config.source == "per_unit_inverse_inertia":
        return per_unit_inertia_scale(1.0 / np.diag(np.linalg.inv(mass)), config.reference_inertia)
    inertia = np.diag(mass)
    if config.source == "home_inertia":
        return inertia / inertia.max()
    return per_unit_inertia_scale(inertia, config.reference_inertia)


def scale_at_start(config: JointScaleConfig, inputs: ControllerInputs, scale: np.ndarray) -> np.ndarray:
    """K where the run starts, at home: ``scale`` (``joint_scale``'s k or K), or under ``posture: reference`` the
    scale read at q_d(0) = q_home, as ``diagrams.posture_scale`` reads it there."""
    if config.posture != "reference":
        return scale
    return posture_scale_at(inputs.plant, inputs.home, joint_damping(inputs.plant), config.damping_frequency,
                            config.reference_inertia)


def add_following_scale(*, config: JointScaleConfig, builder: DiagramBuilder, inputs: ControllerInputs, u):
    """tau = K(q_d) u (``diagrams.posture_scale``), and K at the reference's range's corners (q_min, home, q_max)."""
    model, damping = posture_model(inputs.plant_config), joint_damping(inputs.plant)
    tau = add_posture_scale(builder=builder, model=model, x_desired=inputs.x_desired, u=u, damping=damping,
                            damping_frequency=config.damping_frequency, reference_inertia=config.reference_inertia)
    envelope = reference_envelope(inputs.reference, inputs.plant_config)
    gains = [posture_scale_at(model, q, damping, config.damping_frequency, config.reference_inertia)
             for q in (envelope.q_min, inputs.home, envelope.q_max)]
    return tau, gains
