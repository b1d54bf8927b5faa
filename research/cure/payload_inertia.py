"""What the bench's payload leaves of the loop's gain, per arm: at each payload case's home, the scale's inertia
without the payload against the plant's with it. The scale K = (M + D / w) / M_ref makes the plant's input matrix
I / M_ref; the grasped payload, which no controller is told of, makes it (M_p + D / w)^-1 (M + D / w) / M_ref, whose
smallest eigenvalue is the share of the loop gain left in the direction the payload weighs most (1: none lost). Read
beside each arm's payload row of the committed bench (docs/results/bench/bench.csv).

    PYTHONPATH=. .venv/bin/python research/cure/payload_inertia.py   # docs/results/cure/payload-inertia.{json,md}
"""

import csv
import json
import pathlib

import numpy as np
from pydrake.multibody.tree import RotationalInertia, SpatialInertia

from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import joint_damping, payload_body
from afofc_drake.scenario import load_scenario
from afofc_drake.studies.bench import load_bench_spec
from afofc_drake.studies.bench.cases import plant_text
from afofc_drake.studies.bench.spec import _rated

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULTS = ROOT / "docs" / "results" / "cure"
SPEC = ROOT / "specs" / "bench" / "default.yaml"
BENCH = ROOT / "docs" / "results" / "bench" / "bench.csv"


def gain_left(plant, body, mass: float, q, damping) -> float:
    """min eig((M_p(q) + D) ^-1 (M(q) + D)) [-]: M_p with a point mass ``mass`` [kg] at ``body``'s origin."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    unloaded = plant.CalcMassMatrix(context) + damping
    inertia = body.CalcSpatialInertiaInBodyFrame(context)
    inertia += SpatialInertia.MakeFromCentralInertia(mass, np.zeros(3), RotationalInertia(0.0, 0.0, 0.0))
    body.SetSpatialInertiaInBodyFrame(context, inertia)
    return float(np.linalg.eigvals(np.linalg.solve(plant.CalcMassMatrix(context) + damping, unloaded)).real.min())


def main() -> None:
    spec = load_bench_spec(SPEC)
    frequency = load_scenario(spec.controllers["generic"].base).controller.joint_scale.damping_frequency
    rows = list(csv.DictReader(BENCH.open()))
    arms = []
    for arm in spec.arms:
        payload = [_rated(item, arm) for item in spec.errors["payload"]]  # the bench's payload row, sized for the arm
        base = spec.controllers["generic"].base
        scenario = load_scenario(base, [f"plant={plant_text(arm.plant)}", *arm.set, *payload])
        plant = make_loop_plant(arm.plant)
        mass = scenario.payload.mass
        body = payload_body(plant, scenario.payload.body)
        damping = np.diag(joint_damping(plant)) / frequency
        mine = [r for r in rows if r["arm"] == arm.name and r["error"] == "payload"]
        left = [gain_left(plant, body, mass, np.array(json.loads(r["home"])), damping) for r in mine]
        arms.append({"arm": arm.name, "damping_frequency": frequency, "payload_kg": mass, "link": body.name(),
                     "gain_left_median": float(np.median(left)),
                     "gain_left_min": float(np.min(left)), "gain_left_max": float(np.max(left)),
                     "payload_success": sum(int(r["success"]) for r in mine), "cases": len(mine)})
        print(arms[-1], flush=True)
    (RESULTS / "payload-inertia.json").write_text(json.dumps(arms, indent=1) + "\n")  # records a quote can pick
    lines = ["| arm | payload [kg] | on link | gain left, median (range) | bench payload row |",
             "|---|---|---|---|---|"]
    lines += [f"| {a['arm']} | {a['payload_kg']:g} | {a['link']} | {a['gain_left_median']:.2f} "
              f"({a['gain_left_min']:.2f} to {a['gain_left_max']:.2f}) | {a['payload_success']} of {a['cases']} |"
              for a in arms]
    (RESULTS / "payload-inertia.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
