"""The fuzzy controller's mass-matrix torque scale read where the reference is, at every evaluation:

    tau = K(q_d) u,   K(q) = (M(q) + diag(D) / w) / M_ref        (laws.joint_scale.per_unit_mass_matrix_scale at q)

of Drake primitives: ``InverseDynamics`` on the controller's own gravity-free model of the plant gives M(q_d) vd at
q' = 0 (vd = u / M_ref), a ``MatrixGain`` the damping's share. Read at one posture (the reference's centre), the
scale leaves the plant's input matrix M(q)^-1 K far from I / M_ref wherever M moves fast: near the Panda's nearly
coaxial joints 1 and 3 (q2 near 0) the decentralised laws then push those two joints apart until the arm is lost
(docs: the cure, docs/results/cure/posture-scale.md). Read at q_d, the input matrix is I / M_ref along the whole
task while the arm tracks, and no sensor noise or delay enters the scale."""

import numpy as np
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import Adder, MatrixGain

from afofc_drake.laws.joint_scale import impedance_inertia, per_unit_mass_matrix_scale
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import mass_matrix_at


def posture_model(plant_config):
    """The controller's own model of the plant (continuous, the file's masses; a payload given to the loop's plant
    is not in it) with gravity off: its inverse dynamics at q' = 0 is M(q) vd alone."""
    model = make_loop_plant(plant_config)
    model.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    return model


def posture_scale_at(model, q, damping, damping_frequency: float, reference_inertia: float) -> np.ndarray:
    """K(q) (n x n) [-], what ``add_posture_scale`` applies at the posture q [rad] (any plant of the arm: M does not
    depend on gravity)."""
    return per_unit_mass_matrix_scale(impedance_inertia(mass_matrix_at(model, q), damping, damping_frequency),
                                      reference_inertia)


def add_posture_scale(*, builder: DiagramBuilder, model, x_desired: OutputPort, u: OutputPort, damping,
                      damping_frequency: float, reference_inertia: float) -> OutputPort:
    """tau = K(q_d) u (n) [N m] from ``u`` (n) [N m per M_ref] and ``x_desired`` = (q_d [rad], q_d' [rad/s]), with
    ``model`` (``posture_model``), ``damping`` D (n) [N m s/rad], w = ``damping_frequency`` [rad/s] (0: no share)
    and M_ref = ``reference_inertia`` [kg m^2]. Blocks: ``joint_scale_posture`` ((q_d, 0), a MatrixGain),
    ``joint_scale_acceleration`` (u / M_ref), ``joint_scale`` (InverseDynamics) and, where some joint is damped and
    w > 0, ``joint_scale_damping`` (diag(D) / (w M_ref)) and ``joint_scale_sum``."""
    n = model.num_velocities()
    add = builder.AddNamedSystem
    posture = add("joint_scale_posture", MatrixGain(np.block([[np.eye(n), np.zeros((n, n))],
                                                               [np.zeros((n, 2 * n))]])))
    acceleration = add("joint_scale_acceleration", MatrixGain(np.eye(n) / reference_inertia))
    inertia = add("joint_scale", InverseDynamics(model, InverseDynamics.InverseDynamicsMode.kInverseDynamics))
    # InverseDynamics keeps a pointer to the model, which its binding does not keep alive: the block's wrapper does
    # (the builder, then the diagram, keep the wrapper of a system they own).
    inertia.model = model
    builder.Connect(x_desired, posture.get_input_port())
    builder.Connect(posture.get_output_port(), inertia.get_input_port_estimated_state())
    builder.Connect(u, acceleration.get_input_port())
    builder.Connect(acceleration.get_output_port(), inertia.get_input_port_desired_acceleration())
    damping = np.asarray(damping, dtype=float)
    if damping_frequency == 0 or not np.any(damping):
        return inertia.get_output_port()
    share = add("joint_scale_damping", MatrixGain(np.diag(damping / (damping_frequency * reference_inertia))))
    total = add("joint_scale_sum", Adder(2, n))
    builder.Connect(u, share.get_input_port())
    builder.Connect(inertia.get_output_port(), total.get_input_port(0))
    builder.Connect(share.get_output_port(), total.get_input_port(1))
    return total.get_output_port()
