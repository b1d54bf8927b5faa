"""Why the Panda fell on the multi-sine under the mass-matrix torque scale (docs: smooth torque, issue 33): no runs,
the model along the task.

For the generic multi-sine (arm-sines-output-feedback) on the Panda at its searched home and at its ready posture,
and for the posture the scale K = (M(q_s) + D / w) / M_ref reads, q_s the task's start (sines start at the edge of
their range: the scale before) or its centre (the offset: the scale now):

- per joint, the load u_j = max over one period of |(K^-1 tau)_j|, tau = M(q_d) q_d'' + C(q_d, q_d') q_d' + g(q_d)
  + D q_d' (the torque the path needs, Drake's inverse dynamics), against the budget's cap effort_j / K_jj; the
  row gives the joint with the least ratio cap / load;
- the eigenvalues of M_ref M(q_d)^-1 K along the path (1: the reference's loop gain).

Writes docs/results/chatter/sines-scale.{json,md}:

    PYTHONPATH=. .venv/bin/python research/sines_scale_study.py
"""

import json
import sys
from pathlib import Path

import numpy as np

from afofc_drake.diagrams.references import reference_centre, reference_start
from afofc_drake.diagrams.references.sines import sines_value
from afofc_drake.laws.joint_scale import effort_cap, impedance_inertia
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import effort_limits, joint_damping, mass_matrix_at
from afofc_drake.scenario import load_scenario

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "chatter"
PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
POSTURES = {"searched home": [], "ready posture": ["reference.offset=[0, -0.785, 0, -2.356, 0, 1.571, 0.785]"]}
SAMPLES = np.arange(0.0, 4.0, 0.01)  # [s] one period of the harmonics (0.25, 0.5, 1 Hz)


def rows() -> list[dict]:
    out = []
    for posture, sets in POSTURES.items():
        scenario = load_scenario("arm-sines-output-feedback", [PANDA, *sets])
        plant = make_loop_plant(scenario.plant)
        context = plant.CreateDefaultContext()
        damping, effort = joint_damping(plant), effort_limits(plant)
        scale = scenario.controller.joint_scale
        q, v, a = sines_value(scenario.reference, SAMPLES)
        taus, masses = [], []
        for qi, vi, ai in zip(q, v, a, strict=True):
            plant.SetPositions(context, qi)
            plant.SetVelocities(context, vi)
            gravity = plant.CalcGravityGeneralizedForces(context)
            masses.append(impedance_inertia(plant.CalcMassMatrix(context), damping, scale.damping_frequency))
            taus.append(plant.CalcMassMatrix(context) @ ai + plant.CalcBiasTerm(context) - gravity + damping * vi)
        for read, q_s in (("start", reference_start(scenario.reference)),
                          ("centre", reference_centre(scenario.reference))):
            K = impedance_inertia(mass_matrix_at(plant, q_s), damping, scale.damping_frequency) / scale.reference_inertia
            load = np.abs(np.array(taus) @ np.linalg.inv(K).T).max(axis=0)
            cap = effort_cap(K, effort)
            j = int(np.argmin(cap / load))
            eig = np.array([np.linalg.eigvals(scale.reference_inertia * np.linalg.solve(M, K)).real for M in masses])
            out.append({"posture": posture, "scale read at": read, "joint": j + 1, "load": float(load[j]),
                        "cap": float(cap[j]), "eig_min": float(eig.min()), "eig_max": float(eig.max())})
    return out


def markdown(table: list[dict]) -> str:
    lines = [("| Panda's home | scale read at | tightest joint | its load u_j along the path [N m] | its cap "
              "effort_j / K_jj [N m] | cap / load | eigenvalues of M_ref M^-1 K along the path |"),
             "|---|---|---|---|---|---|---|"]
    for r in table:
        lines.append(f"| {r['posture']} | {r['scale read at']} | {r['joint']} | {r['load']:.1f} | {r['cap']:.1f} | "
                     f"{r['cap'] / r['load']:.2f} | {r['eig_min']:.2f} to {r['eig_max']:.2f} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    table = rows()
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "sines-scale.json").write_text(json.dumps(table, indent=1) + "\n")
    (OUT / "sines-scale.md").write_text(markdown(table) + "\nMade by `python research/sines_scale_study.py`.\n")
    print(markdown(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
