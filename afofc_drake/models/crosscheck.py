"""Cross-check M, C(q,v)v and G of one arm three ways: closed form, Pinocchio, Drake.

Tolerance: |a - b| <= ATOL + RTOL_LARGE * scale, where scale is the largest |value| of that
quantity over the samples. The 2-DOF arms use ATOL = 1e-9 alone; arms with more joints add
RTOL_LARGE = 1e-9 (their torques reach tens of N m, so round-off grows with them).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin

from afofc_drake.models.robots import Robot, effort_limits

ATOL = 1e-9
RTOL_LARGE = 1e-9
SKEW_TOL = 1e-6  # M' by central differences (h = 1e-6): O(h^2) truncation plus round-off / h
Q_RANGE = np.pi  # [rad] samples |q| <= pi
V_RANGE = 5.0  # [rad/s] samples |v| <= 5
TAU_RANGE = 10.0  # [N m] samples |tau_j| <= min(this, the joint's effort limit)


@dataclasses.dataclass
class CheckRow:
    quantity: str  # "M", "Cv", "G", "qdd" (forward dynamics with joint damping), ...
    pair: str  # e.g. "pinocchio-drake"
    max_abs_diff: float
    tolerance: float
    expect_equal: bool = True  # False for "Pinocchio's C differs from the paper's C"

    @property
    def ok(self) -> bool:
        if self.expect_equal:
            return bool(self.max_abs_diff <= self.tolerance)
        return bool(self.max_abs_diff > self.tolerance)


@dataclasses.dataclass
class CheckReport:
    robot: str
    samples: int
    seed: int
    rows: list[CheckRow]

    @property
    def ok(self) -> bool:
        return all(r.ok for r in self.rows)

    def table(self) -> str:
        lines = [f"{self.robot}: {self.samples} samples, seed {self.seed}",
                 f"{'quantity':<10}{'pair':<22}{'max |diff|':>12}{'tolerance':>12}  result"]
        for r in self.rows:
            verdict = "ok" if r.ok else "FAIL"
            rel = "<=" if r.expect_equal else ">"
            lines.append(f"{r.quantity:<10}{r.pair:<22}{r.max_abs_diff:12.3e}{r.tolerance:12.1e}  {verdict} ({rel} tol)")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"robot": self.robot, "samples": self.samples, "seed": self.seed, "ok": self.ok,
                "rows": [dict(dataclasses.asdict(r), ok=r.ok) for r in self.rows]}


class _Evaluators:
    """M, Cv, G and forward dynamics of one robot from each library, in Drake's joint order."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.plant = robot.plant
        self.context = self.plant.CreateDefaultContext()
        self.data = robot.pin_model.createData()
        self.perm = robot.pin_to_drake_v
        self.inv = np.argsort(self.perm)  # x_drake = x_pin[inv]
        self.B = self.plant.MakeActuationMatrix()  # tau = B u, actuator order -> velocity order

    def _pin(self, x_drake):
        return np.asarray(x_drake)[self.perm]

    def _drake_mat(self, m_pin):
        return m_pin[np.ix_(self.inv, self.inv)]

    def drake(self, q, v):
        self.plant.SetPositions(self.context, q)
        self.plant.SetVelocities(self.context, v)
        return (self.plant.CalcMassMatrix(self.context), self.plant.CalcBiasTerm(self.context),
                -self.plant.CalcGravityGeneralizedForces(self.context))

    def drake_qdd(self, q, v, tau):
        self.plant.SetPositions(self.context, q)
        self.plant.SetVelocities(self.context, v)
        u = np.linalg.lstsq(self.B, tau, rcond=None)[0]
        self.plant.get_actuation_input_port().FixValue(self.context, u)
        return self.plant.EvalTimeDerivatives(self.context).CopyToVector()[self.plant.num_positions():]

    def pinocchio(self, q, v):
        model, data = self.robot.pin_model, self.data
        qp, vp = self._pin(q), self._pin(v)
        M = pin.crba(model, data, qp)
        M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
        G = pin.computeGeneralizedGravity(model, data, qp).copy()
        Cv = pin.nonLinearEffects(model, data, qp, vp) - G
        return self._drake_mat(M), Cv[self.inv], G[self.inv]

    def pinocchio_qdd(self, q, v, tau):
        # Joint damping is part of Drake's dynamics, not of Pinocchio's ABA: subtract it here.
        model = self.robot.pin_model
        qp, vp = self._pin(q), self._pin(v)
        return pin.aba(model, self.data, qp, vp, self._pin(tau) - model.damping * vp)[self.inv]

    def pinocchio_coriolis(self, q, v):
        C = pin.computeCoriolisMatrix(self.robot.pin_model, self.data, self._pin(q), self._pin(v))
        return self._drake_mat(C)


def check_model(robot: Robot, samples: int = 200, seed: int = 0) -> CheckReport:
    """Largest differences over seeded random states |q| <= pi, |v| <= 5 rad/s, and torques within
    +-min(TAU_RANGE, the joint's effort limit)."""
    if samples < 1:
        raise ValueError(f"samples must be >= 1, got {samples}")
    ev = _Evaluators(robot)
    n = robot.num_joints
    rng = np.random.default_rng(seed)
    arm = robot.closed_form
    diffs: dict[tuple[str, str], float] = {}
    scale: dict[str, float] = {}

    def record(quantity, pair, a, b):
        key = (quantity, pair)
        diffs[key] = max(diffs.get(key, 0.0), float(np.max(np.abs(a - b))))
        scale[quantity] = max(scale.get(quantity, 0.0), float(np.max(np.abs(a))))

    # Within each joint's effort limit: Drake clips an actuation beyond it, Pinocchio's ABA does not.
    torque_range = np.minimum(TAU_RANGE, effort_limits(robot.plant))
    h = 1e-6
    for _ in range(samples):
        q = rng.uniform(-Q_RANGE, Q_RANGE, n)
        v = rng.uniform(-V_RANGE, V_RANGE, n)
        tau = rng.uniform(-1.0, 1.0, n) * torque_range
        dM, dCv, dG = ev.drake(q, v)
        pM, pCv, pG = ev.pinocchio(q, v)
        record("M", "pinocchio-drake", pM, dM)
        record("Cv", "pinocchio-drake", pCv, dCv)
        record("G", "pinocchio-drake", pG, dG)
        record("qdd", "pinocchio-drake", ev.pinocchio_qdd(q, v, tau), ev.drake_qdd(q, v, tau))
        if arm is not None:
            cM, cCv, cG = arm.mass_matrix(q), arm.bias(q, v), arm.gravity(q)
            for lib, (M, Cv, G) in (("pinocchio", (pM, pCv, pG)), ("drake", (dM, dCv, dG))):
                record("M", f"closed-{lib}", cM, M)
                record("Cv", f"closed-{lib}", cCv, Cv)
                record("G", f"closed-{lib}", cG, G)
        # Christoffel C of Pinocchio: M' - 2C skew, with M' = dM/dq . v by central differences.
        Cp = ev.pinocchio_coriolis(q, v)
        Mdot = (ev.pinocchio(q + h * v, v)[0] - ev.pinocchio(q - h * v, v)[0]) / (2 * h)
        N = Mdot - 2 * Cp
        record("M'-2C", "skew (N + N^T)", N + N.T, 0.0)
        record("Cv", "pinocchio C v-nle", Cp @ v, pCv)
        if arm is not None:
            record("C", "pinocchio-paper", Cp, arm.coriolis_matrix(q, v))

    atol, rtol = (ATOL, 0.0) if n <= 2 else (ATOL, RTOL_LARGE)
    rows = []
    for (quantity, pair), d in diffs.items():
        if quantity == "M'-2C":
            tol = SKEW_TOL * max(1.0, scale["M"])
        elif quantity == "C":
            tol = 1e-3  # the matrices differ by O(1); Cv agreement is checked above
        else:
            tol = atol + rtol * scale[quantity]
        rows.append(CheckRow(quantity, pair, d, tol, expect_equal=quantity != "C"))
    return CheckReport(robot.name, samples, seed, rows)
