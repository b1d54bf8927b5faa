"""The paper's planar 2-DOF arm in closed form, and the URDF that realises it.

Point masses m1, m2 sit at the ends of links of length l1, l2 (massless rods). With
t1 = m1 l1^2 and t2 = m2 l2^2 and l1 = l2 = 1 this is the paper's Section V arm
(t1 = t2 = 4 for m1 = m2 = 4 kg).

Horizontal arm (``vertical=False``): both joint axes are parallel to gravity, so G = 0.
Vertical arm: the axes are horizontal (world -y) and q = 0 points the arm along +x, so the
link heights are l1 sin q1 and l1 sin q1 + l2 sin(q1 + q2).
"""

import dataclasses
import math

import numpy as np

from afofc_drake.validation import CheckContext, InputError, require_finite, require_positive

# Where an arm built in Python (not read from a scenario) names its bad field.
ARM_CONTEXT = CheckContext(prefix="TwoLinkArm")


@dataclasses.dataclass
class TwoLinkArm:
    """Geometry and masses of the planar arm; validated on construction (and by ``validate``).

    Mutable so that it can be a node of a YAML-loaded scenario (`plant:`).
    """

    l1: float = 1.0  # [m] link 1 length (joint 1 to mass 1 and joint 2)
    l2: float = 1.0  # [m] link 2 length (joint 2 to mass 2)
    m1: float = 4.0  # [kg] point mass at the end of link 1
    m2: float = 4.0  # [kg] point mass at the end of link 2
    vertical: bool = False  # False: horizontal plane, G = 0 (the paper's arm)
    g: float = 9.81  # [m/s^2] gravity magnitude (used by Drake and Pinocchio too)

    def __post_init__(self):
        self.validate(ARM_CONTEXT)

    def validate(self, context: CheckContext) -> None:
        prefix = context.prefix
        for field in ("l1", "l2", "m1", "m2"):
            require_positive(f"{prefix}.{field}", getattr(self, field))
        require_finite(f"{prefix}.g", self.g)
        if self.g < 0:
            raise InputError(f"{prefix}.g must be >= 0 [m/s^2], got {self.g!r}")

    num_joints = 2

    @property
    def theta1(self) -> float:
        """t1 = m1 l1^2 [kg m^2]; the paper's parameter when l1 = l2."""
        return self.m1 * self.l1**2

    @property
    def theta2(self) -> float:
        """t2 = m2 l2^2 [kg m^2]; the paper's parameter when l1 = l2."""
        return self.m2 * self.l2**2

    def mass_matrix(self, q) -> np.ndarray:
        """M(q) [kg m^2], (2, 2)."""
        c2 = math.cos(q[1])
        l1, l2, m1, m2 = self.l1, self.l2, self.m1, self.m2
        m22 = m2 * l2**2
        m12 = m22 + m2 * l1 * l2 * c2
        m11 = m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2)
        return np.array([[m11, m12], [m12, m22]])

    def coriolis_matrix(self, q, v) -> np.ndarray:
        """The paper's C(q, q') as printed [kg m^2/s], with t2 generalised to m2 l1 l2.

        Not the Christoffel C (M' - 2C is not skew for it); only C v is unique.
        """
        h = self.m2 * self.l1 * self.l2 * math.sin(q[1])
        return np.array([[-2 * h * v[1], -h * v[1]], [h * v[0], 0.0]])

    def bias(self, q, v) -> np.ndarray:
        """C(q, q') q' [N m]."""
        return self.coriolis_matrix(q, v) @ np.asarray(v, dtype=float)

    def gravity(self, q) -> np.ndarray:
        """G(q) [N m]: dV/dq; zero for the horizontal arm."""
        if not self.vertical:
            return np.zeros(2)
        c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
        g2 = self.m2 * self.g * self.l2 * c12
        return np.array([(self.m1 + self.m2) * self.g * self.l1 * c1 + g2, g2])

    def forward_dynamics(self, q, v, tau) -> np.ndarray:
        """q'' = M^-1 (tau - C q' - G) [rad/s^2]."""
        return np.linalg.solve(self.mass_matrix(q), np.asarray(tau) - self.bias(q, v) - self.gravity(q))


PAPER_ARM = TwoLinkArm()


def _point_mass_link(name: str, mass: float, x: float) -> str:
    # A zero inertia tensor is a point mass; Drake and Pinocchio both accept it.
    return f"""  <link name="{name}">
    <inertial>
      <origin xyz="{x!r} 0 0" rpy="0 0 0"/>
      <mass value="{mass!r}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="{x / 2!r} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.04" length="{x!r}"/></geometry>
    </visual>
    <visual>
      <origin xyz="{x!r} 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.09"/></geometry>
    </visual>
  </link>
"""


def _revolute(name: str, parent: str, child: str, xyz: str, rpy: str) -> str:
    # `revolute` (not `continuous`): Pinocchio gives a continuous joint two positions (cos, sin).
    return f"""  <joint name="{name}" type="revolute">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{xyz}" rpy="{rpy}"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e6" upper="1e6" effort="1e6" velocity="1e6"/>
  </joint>
  <transmission name="{name}_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="{name}"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="{name}_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
"""


def two_link_urdf(arm: TwoLinkArm = PAPER_ARM) -> str:
    """URDF text of ``arm``: root link ``world`` (a fixed base in both Drake and Pinocchio)."""
    # Vertical: rotating the first joint frame by +90 deg about x turns its z axis into world -y.
    base_rpy = "1.5707963267948966 0 0" if arm.vertical else "0 0 0"
    return (
        f'<?xml version="1.0"?>\n<robot name="two_link_arm">\n'
        f'  <!-- {arm} -->\n'
        '  <link name="world"/>\n'
        + _point_mass_link("link1", arm.m1, arm.l1)
        + _point_mass_link("link2", arm.m2, arm.l2)
        + _revolute("joint1", "world", "link1", "0 0 0", base_rpy)
        + _revolute("joint2", "link1", "link2", f"{arm.l1!r} 0 0", "0 0 0")
        + "</robot>\n"
    )
