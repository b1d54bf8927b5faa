"""Why the Panda was lost on its nearly coaxial homes, and what the scale that follows the reference changes: the
bench's first Panda case (panda/generic/ideal/none/000, q2 = 0.03 rad at home, crossing 0 on its first move) run with
K read once at the task's centre (``controller.joint_scale.posture=centre``) and with K read at q_d
(``reference``, the preset's), the rest as the third round had it (``THIRD_ROUND``: Theta from zero, eps0 6 ms).
Along each run, the plant's input matrix per unit, M(q)^-1 K M_ref (I wherever K is M at q), read at the logged q:
its eigenvalues' spread and the worst joint's error.

    PYTHONPATH=. .venv/bin/python research/cure/posture_scale.py   # docs/results/cure/posture-scale.{json,md}
"""

import json
import pathlib

import numpy as np

from afofc_drake.diagrams.posture_scale import posture_model, posture_scale_at
from afofc_drake.models.robots import joint_damping
from afofc_drake.scenario import apply_overrides
from afofc_drake.simulation import simulate
from afofc_drake.studies.bench import bench_cases, load_bench_spec
from afofc_drake.studies.bench.rows import judge

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results" / "cure"
CASE = "panda/generic/ideal/none/000"
TIMES = (0.0, 0.5, 1.0, 1.2, 1.4)  # [s] where the table reads each run
# the scale alone changed: Theta from zero, eps0 6 ms, the load margin 1.5, the damping at 100 rad/s
THIRD_ROUND = ["controller.fuzzy.warm_start=false", "controller.robust.eps0=0.006",
               "controller.joint_scale.load_margin=1.5", "controller.joint_scale.damping_frequency=100.0"]


def main() -> None:
    spec = load_bench_spec(ROOT / "specs" / "bench" / "default.yaml")
    case = next(c for c in bench_cases(spec) if c.run == CASE)
    scale = apply_overrides(case.scenario, THIRD_ROUND).controller.joint_scale  # the third round's scale
    model = posture_model(case.scenario.plant)
    damping = joint_damping(model)
    centre = posture_scale_at(model, case.scenario.reference.q[0], damping, scale.damping_frequency,
                              scale.reference_inertia)  # the waypoints' centre is their start, the home
    out = {"case": CASE, "home_q2": float(case.scenario.home[1]), "runs": []}
    for posture in ("centre", "reference"):
        outcome = simulate(apply_overrides(case.scenario, [*THIRD_ROUND, f"controller.joint_scale.posture={posture}"]))
        judged = judge(outcome, spec.tolerance, spec.chatter)
        t, q, q_d = outcome.arrays["t"], outcome.arrays["q"], outcome.arrays["q_desired"]
        samples = []
        for at in TIMES:
            i = int(np.searchsorted(t, at - 1e-9))
            if i >= len(t):
                break
            K = centre if posture == "centre" else posture_scale_at(model, q_d[i], damping, scale.damping_frequency,
                                                                    scale.reference_inertia)
            # M(q)^-1 K M_ref = K(q)^-1 K, with K(q) the scale read at q
            eig = np.linalg.eigvals(np.linalg.solve(posture_scale_at(model, q[i], damping, scale.damping_frequency,
                                                                     scale.reference_inertia), K)).real
            samples.append({"t": float(t[i]), "q2": float(q[i][1]), "eig_min": float(eig.min()),
                            "eig_max": float(eig.max()), "worst_error": float(np.abs(q[i] - q_d[i]).max())})
        out["runs"].append({"posture": posture, "status": str(outcome.status.value), "message": outcome.message,
                            "reason": str(judged.reason), "steady_rms": judged.steady_rms, "chatter": judged.chatter,
                            "rate_ratio": judged.rate_ratio, "samples": samples})
    (RESULTS / "posture-scale.json").write_text(json.dumps(out, indent=1) + "\n")
    rows = ["| K read at | t [s] | q2 [rad] | eig of M(q)^-1 K M_ref, min / max | worst joint's error [rad] |",
            "|---|---|---|---|---|"]
    for run in out["runs"]:
        rows += [f"| {run['posture']} | {s['t']:.2f} | {s['q2']:.3f} | {s['eig_min']:.2f} / {s['eig_max']:.2f} | "
                 f"{s['worst_error']:.3g} |" for s in run["samples"]]
    rows += ["", "| K read at | status | bench verdict | steady RMS [rad] | chatter | rate / limit |",
             "|---|---|---|---|---|---|"]
    rows += [f"| {r['posture']} | {r['status']} | {r['reason']} | {r['steady_rms']:.3g} | {r['chatter']:.1%} | "
             f"{r['rate_ratio']:.2f} |" for r in out["runs"]]
    rows += ["", f"`research/cure/posture_scale.py`: the bench's case {CASE} (home q2 = {out['home_q2']:.3f} rad)."]
    (RESULTS / "posture-scale.md").write_text("\n".join(rows) + "\n")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
