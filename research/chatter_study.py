"""What makes the fuzzy controller chatter, measured at the control tick (docs: smooth torque, issue 33).

Each row is one run of a preset with a few ``--set`` overrides, logged at every tick (``log_period`` = the
controller's period, 1 ms unless the row changes it). From the torque the plant receives, over t >= steady_start:

- chatter share per joint: x = tau_j minus its mean, X = rfft(x); the share of sum |X_k|^2 over f_k > 20 Hz
  in the sum over f_k > 0 (every shipped task lives below 2 Hz);
- the largest torque rate [N m/s] = max |diff tau_j| / tick; the total variation per second = sum |diff tau_j| /
  window.

Groups (``--only``): ``cause`` (each candidate alone, then together, on the Panda and the UR5 under the generic
preset and on the 2-DOF tuned preset, short runs), ``front`` (the generic preset's gains on every arm of the arms
table, the tracking against the smoothness, then the mass-matrix scale; it also writes knee.md), ``shipped`` (the
shipped presets as they are, full runs, the generic one on the multi-sine too), ``panda`` and ``two-link`` (gains on
the Panda and on the 2-DOF tuned preset), ``scale`` (no runs: the eigenvalues of each joint scale's input matrix
M^-1 K per arm, docs: smooth torque). Each writes docs/results/chatter/GROUP.{csv,json,md}:

    PYTHONPATH=. .venv/bin/python research/chatter_study.py [--only GROUP ...] [--workers 2]
"""

import argparse
import csv
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "docs" / "results" / "chatter"
CUTOFF = 20.0  # [Hz]
WALL_BUDGET = 150.0  # [s] a row that takes longer reads "timeout" (the continuous Panda: a stiff joint's tiny steps)
CHATTER_SHARE = 0.05  # [-] the target: at most this share of the torque's power above the cut-off, every joint
SHORT = ["duration=8.0", "steady_start=4.0"]  # two periods of a 4 s square wave would change the task; these are
# the preset's own 8 s period, its first half-period left out of the window

ARMS = {  # the arms table's arms (docs: arms)
    "Panda": "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}",
    "xArm7": "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}",
    "Z1": "plant=!UrdfArm {file: z1_description/urdf/z1.urdf}",
    "SO-100": "plant=!UrdfArm {file: so_arm_description/urdf/so100.urdf}",
    "UR3": "plant=!LibraryRobot {name: ur3}",
    "UR5": "plant=!LibraryRobot {name: ur5}",
    "UR10": "plant=!LibraryRobot {name: ur10}",
    "three-link": "plant=!UrdfArm {file: examples/three_link_arm.urdf}",
}

# The candidates, each alone, then together (the generic preset's values first: Gd 1e8, Gs 3e5, Q 1000, eps0
# 0.002, eps 0.001; the tuned 2-DOF preset's: Gd 4.93e7, Gs 8.87e5, Q 117, eps0 0.00133, eps 0.00199).
CANDIDATES = {
    "as shipped": [],
    "Gd / 100": ["controller.fuzzy.gamma=__GD100__"],
    "Gs / 100": ["controller.robust.gamma=__GS100__"],
    "Q position weight 30": ["controller.gains.Q=__Q30__"],
    "eps0 x 10": ["controller.robust.eps0=__EPS0X10__"],
    "eps0 x 100": ["controller.robust.eps0=__EPS0X100__"],
    "observer eps 0.005": ["observer.eps=0.005"],
    "budget / 2": ["controller.fuzzy.lo=__LO2__", "controller.fuzzy.hi=__HI2__"],
    "torque filter T = 5 ms": ["torque_filter.time_constant=0.005"],
    "torque filter T = 20 ms": ["torque_filter.time_constant=0.02"],
    "tick 0.5 ms (controller and plant)": ["sampling.period=0.0005", "log_period=0.0005"],
    "continuous plant, 1 ms controller": ["sampling.plant=continuous"],
    "continuous controller and plant": ["sampling.period=0.0", "sampling.plant=continuous"],
    "Gd / 100 and Q 30": ["controller.fuzzy.gamma=__GD100__", "controller.gains.Q=__Q30__"],
    "Gd / 100, Q 30, eps0 x 10": ["controller.fuzzy.gamma=__GD100__", "controller.gains.Q=__Q30__",
                                  "controller.robust.eps0=__EPS0X10__"],
}
# The presets as they were before this study (the groups below start from them, so that a rerun gives the same
# rows after the presets changed): the generic preset's Gd, Q and joint scale, the tuned 2-DOF preset's Gd and Q.
BEFORE = {"arm-output-feedback": ["controller.fuzzy.gamma=1e8", "controller.gains.Q=[1000.0, 1.0]",
                                  "controller.joint_scale.source=per_unit_inertia", "controller.robust.eps0=0.002",
                                  "controller.joint_scale.load_margin=2.0",
                                  "controller.joint_scale.damping_frequency=0.0",
                                  "controller.joint_scale.posture=centre"],
          "tuned-output-feedback": ["controller.fuzzy.gamma=4.93e7", "controller.gains.Q=[117.0, 117.0, 1.0, 1.0]"]}


def _before(rows: list[dict]) -> list[dict]:
    return [{**r, "set": [*BEFORE[r["preset"]], *r["set"]]} for r in rows]


CAUSE_BASES = {  # name -> (preset, overrides, values the placeholders take)
    "Panda, arm-output-feedback": ("arm-output-feedback", [ARMS["Panda"]],
                                   {"GD": 1e8, "GS": 3e5, "Q": None, "EPS0": 0.002, "LO": -95.0, "HI": 95.0}),
    "UR5, arm-output-feedback": ("arm-output-feedback", [ARMS["UR5"]],
                                 {"GD": 1e8, "GS": 3e5, "Q": None, "EPS0": 0.002, "LO": -95.0, "HI": 95.0}),
    "2-DOF, tuned-output-feedback": ("tuned-output-feedback", [],
                                     {"GD": 4.93e7, "GS": 8.87e5, "Q": 2, "EPS0": 0.00133, "LO": -145.0, "HI": 145.0}),
}


def _fill(overrides: list[str], v: dict) -> list[str]:
    q30 = "[30.0, 1.0]" if v["Q"] is None else "[30.0, 30.0, 1.0, 1.0]"
    words = {"__GD100__": f"{v['GD'] / 100:g}", "__GS100__": f"{v['GS'] / 100:g}", "__Q30__": q30,
             "__EPS0X10__": f"{v['EPS0'] * 10:g}", "__EPS0X100__": f"{v['EPS0'] * 100:g}",
             "__LO2__": f"{v['LO'] / 2:g}", "__HI2__": f"{v['HI'] / 2:g}"}
    out = []
    for word in overrides:
        for key, value in words.items():
            word = word.replace(key, value)
        out.append(word)
    return out


def cause_rows() -> list[dict]:
    rows = []
    for base, (preset, plant, values) in CAUSE_BASES.items():
        for case, overrides in CANDIDATES.items():
            rows.append({"base": base, "case": case, "preset": preset, "set": [*plant, *SHORT, *_fill(overrides, values)]})
    return rows


# The generic preset's gains on every arm (the front: tracking against smoothness). Each row of GAINS is one
# setting of (Gd, Gs, Q's position weight, eps0, observer eps), full runs.
FRONT_GAINS = {
    "inverse inertia, Gd 3e6, Q 100": ["controller.joint_scale.source=per_unit_inverse_inertia",
                                       "controller.fuzzy.gamma=3e6", "controller.gains.Q=[100.0, 1.0]"],
    "inverse inertia, Gd 3e6, Q 100, eps0 0.02, robust box 10": [
        "controller.joint_scale.source=per_unit_inverse_inertia", "controller.fuzzy.gamma=3e6",
        "controller.gains.Q=[100.0, 1.0]", "controller.robust.eps0=0.02", "controller.robust.lo=-10",
        "controller.robust.hi=10"],
    "inverse inertia, Gd 1e7, Q 100, eps0 0.02, robust box 10": [
        "controller.joint_scale.source=per_unit_inverse_inertia", "controller.fuzzy.gamma=1e7",
        "controller.gains.Q=[100.0, 1.0]", "controller.robust.eps0=0.02", "controller.robust.lo=-10",
        "controller.robust.hi=10"],
    "inverse inertia, Gd 3e7, Q 100, eps0 0.02, robust box 10": [
        "controller.joint_scale.source=per_unit_inverse_inertia", "controller.fuzzy.gamma=3e7",
        "controller.gains.Q=[100.0, 1.0]", "controller.robust.eps0=0.02", "controller.robust.lo=-10",
        "controller.robust.hi=10"],
}
# The matrix scale (tau = K u, K = M(q_home) / 2.62: every joint direction the same loop gain at home), its budget's
# load margin, the joint damping counted as inertia at 20 rad/s, and the boundary layer; the first two rows on the
# coupled arms alone (the ones a per-joint scale leaves off).
MASS = ["controller.joint_scale.source=per_unit_mass_matrix", "controller.fuzzy.gamma=3e6",
        "controller.gains.Q=[100.0, 1.0]"]
COUPLED = ("Panda", "xArm7", "Z1", "SO-100")
FRONT_MASS = {
    "mass matrix, Gd 3e6, Q 100": (MASS, COUPLED),
    "mass matrix, margin 1, Gd 3e6, Q 100": ([*MASS, "controller.joint_scale.load_margin=1.0"], COUPLED),
    "mass matrix, margin 1.5, Gd 3e6, Q 100": ([*MASS, "controller.joint_scale.load_margin=1.5"], tuple(ARMS)),
    "mass matrix, margin 1.5, D / 20 rad/s, Gd 3e6, Q 100": (
        [*MASS, "controller.joint_scale.load_margin=1.5", "controller.joint_scale.damping_frequency=20"], tuple(ARMS)),
    "mass matrix, margin 1.5, D / 20 rad/s, Gd 3e6, Q 100, eps0 0.006": (
        [*MASS, "controller.joint_scale.load_margin=1.5", "controller.joint_scale.damping_frequency=20",
         "controller.robust.eps0=0.006"], tuple(ARMS)),
}
# The shipped setting's neighbours in the adaptation rate (the generic preset's gains re-swept under the
# smoothness target, with the chatter columns a sweep's table does not have).
for _gamma in ("2e6", "5e6"):
    FRONT_MASS[f"mass matrix, margin 1.5, D / 20 rad/s, Gd {_gamma}, Q 100, eps0 0.006"] = (
        ["controller.joint_scale.source=per_unit_mass_matrix", f"controller.fuzzy.gamma={_gamma}",
         "controller.gains.Q=[100.0, 1.0]", "controller.joint_scale.load_margin=1.5",
         "controller.joint_scale.damping_frequency=20", "controller.robust.eps0=0.006"], tuple(ARMS))
CONDITIONS = {"nominal": [], "encoder 4096 counts/rev": ["encoder.counts_per_rev=4096"],
              "noise 1e-3 rad": ["encoder.noise_std=0.001", "encoder.seed=1"],
              "delay 1 ms": ["encoder.delay_samples=1", "encoder.sample_period=0.001"]}  # the compare spec's
TWO_LINK_FRONT = {"Gd 5e6, Q 30": ["controller.fuzzy.gamma=5e6", "controller.gains.Q=[30.0, 30.0, 1.0, 1.0]"],
                  "Gd 1e7, Q 30": ["controller.fuzzy.gamma=1e7", "controller.gains.Q=[30.0, 30.0, 1.0, 1.0]"]}


def front_rows() -> list[dict]:
    rows = [{"base": arm, "case": case, "preset": "arm-output-feedback", "set": [plant, *overrides]}
            for case, overrides in FRONT_GAINS.items() for arm, plant in ARMS.items()]
    rows += [{"base": arm, "case": case, "preset": "arm-output-feedback", "set": [ARMS[arm], *overrides]}
             for case, (overrides, arms) in FRONT_MASS.items() for arm in arms]
    rows += [{"base": "2-DOF", "case": f"tuned-output-feedback, {case}, {name}", "preset": "tuned-output-feedback",
              "set": [*overrides, *condition]}
             for case, overrides in TWO_LINK_FRONT.items() for name, condition in CONDITIONS.items()]
    return rows


PANDA_READY = "[0, -0.785, 0, -2.356, 0, 1.571, 0.785]"  # [rad] the Panda's usual ready posture


def shipped_rows() -> list[dict]:
    # The generic preset as shipped on every arm, then on the multi-sine (the smooth task's target: the Panda's
    # torque rate within 1000 N m/s on every joint).
    rows = [{"base": arm, "case": "arm-output-feedback", "preset": "arm-output-feedback", "set": [plant]}
            for arm, plant in ARMS.items()]
    rows += [{"base": arm, "case": "arm-sines-output-feedback", "preset": "arm-sines-output-feedback",
              "set": [ARMS[arm]]} for arm in ("Panda", "xArm7", "UR5")]
    rows.append({"base": "Panda", "case": "arm-sines-output-feedback, at the ready posture",
                 "preset": "arm-sines-output-feedback", "set": [ARMS["Panda"], f"reference.offset={PANDA_READY}"]})
    conditions = CONDITIONS
    for preset in ("tuned-output-feedback", "tuned-state-feedback", "tuned-scaled-output-feedback"):
        rows += [{"base": "2-DOF", "case": f"{preset}, {name}", "preset": preset, "set": overrides}
                 for name, overrides in conditions.items()]
    rows.append({"base": "2-DOF", "case": "tuned-scaled-output-feedback, encoder 2^17, one tick late",
                 "preset": "tuned-scaled-output-feedback",
                 "set": ["encoder.counts_per_rev=131072", "encoder.delay_samples=1"]})  # its tune's fifth condition
    # Its tune held it to the sensors alone: the comparison's other conditions (a disturbance, model errors, the
    # actuator limit, friction, a payload), as the comparison runs them on tuned-output-feedback.
    from afofc_drake.studies.compare import TWO_LINK_SPEC, load_compare_spec

    others = {k: v for k, v in load_compare_spec(TWO_LINK_SPEC).conditions.items() if k not in conditions}
    rows += [{"base": "2-DOF", "case": f"tuned-scaled-output-feedback, {name}", "preset": "tuned-scaled-output-feedback",
              "set": overrides} for name, overrides in others.items()]
    rows.append({"base": "2-DOF", "case": "tuned-nominal-output-feedback", "preset": "tuned-nominal-output-feedback",
                 "set": []})
    return rows


# The cure on the Panda, the hardest arm (short runs): the adaptation rate and Q's position weight under the two
# joint scales. per_unit_inverse_inertia gives joint j the inertia it meets when the others move freely, 1 / (M^-1)_jj,
# so its loop gain (M^-1 diag(k))_jj is 1 / 2.62 kg m^2 on every joint; per_unit_inertia's is (M^-1)_jj M_jj / 2.62,
# up to 5.7 times that on the Panda's joints 1 and 3 (docs: smooth torque).
PANDA_GRID = {
    "joint_scale.source": ["per_unit_inertia", "per_unit_inverse_inertia"],
    "fuzzy.gamma": [1.0e6, 3.0e6, 1.0e7],
    "gains.Q": [[100.0, 1.0], [1000.0, 1.0]],
}
# Then, at the per-unit-inertia scale and Q 100, the robust term's boundary layer and the observer against the tick.
PANDA_SOFT = {
    "fuzzy.gamma": [3.0e6, 1.0e7],
    "robust.eps0": [0.02, 0.05],
    "observer.eps": [0.001, 0.0005],
}

# And the robust term's amplitude: theta_s only grows (its rate Gs s tanh(s / eps0) >= 0), to its box's edge, so the
# box sets the amplitude of the term's switching: (Gd, the box's hi).
PANDA_ROBUST = [(1.0e7, 10.0), (1.0e7, 3.0), (3.0e7, 10.0)]


def panda_rows() -> list[dict]:
    rows = []
    for source in PANDA_GRID["joint_scale.source"]:
        for gamma in PANDA_GRID["fuzzy.gamma"]:
            for q in PANDA_GRID["gains.Q"]:
                rows.append({"base": "Panda", "case": f"{source}, Gd {gamma:g}, Q {q[0]:g}",
                             "preset": "arm-output-feedback",
                             "set": [ARMS["Panda"], *SHORT, f"controller.joint_scale.source={source}",
                                     f"controller.fuzzy.gamma={gamma:g}", f"controller.gains.Q={q}"]})
    for gamma in PANDA_SOFT["fuzzy.gamma"]:
        for eps0 in PANDA_SOFT["robust.eps0"]:
            for eps in PANDA_SOFT["observer.eps"]:
                rows.append({"base": "Panda", "case": f"per_unit_inertia, Gd {gamma:g}, Q 100, eps0 {eps0:g}, eps {eps:g}",
                             "preset": "arm-output-feedback",
                             "set": [ARMS["Panda"], *SHORT, f"controller.fuzzy.gamma={gamma:g}",
                                     "controller.gains.Q=[100.0, 1.0]", f"controller.robust.eps0={eps0:g}",
                                     f"observer.eps={eps:g}"]})
    for source in ("per_unit_inertia", "per_unit_inverse_inertia"):
        for gamma, hi in PANDA_ROBUST:
            rows.append({"base": "Panda", "case": f"{source}, Gd {gamma:g}, Q 100, eps0 0.02, robust box [-{hi:g}, {hi:g}]",
                         "preset": "arm-output-feedback",
                         "set": [ARMS["Panda"], *SHORT, f"controller.joint_scale.source={source}",
                                 f"controller.fuzzy.gamma={gamma:g}", "controller.gains.Q=[100.0, 1.0]",
                                 "controller.robust.eps0=0.02", f"controller.robust.lo={-hi:g}",
                                 f"controller.robust.hi={hi:g}"]})
    return rows


# The cure on the 2-DOF tuned preset (short runs): the adaptation rate, Q's position weight and the boundary layer.
TWO_LINK_GRID = {
    "fuzzy.gamma": [5.0e5, 1.5e6, 5.0e6],
    "gains.Q": [30.0, 117.0],
    "robust.eps0": [0.00133, 0.005],
}


def two_link_rows() -> list[dict]:
    rows = []
    for gamma in TWO_LINK_GRID["fuzzy.gamma"]:
        for q in TWO_LINK_GRID["gains.Q"]:
            for eps0 in TWO_LINK_GRID["robust.eps0"]:
                rows.append({"base": "2-DOF", "case": f"Gd {gamma:g}, Q {q:g}, eps0 {eps0:g}",
                             "preset": "tuned-output-feedback",
                             "set": [*SHORT, f"controller.fuzzy.gamma={gamma:g}",
                                     f"controller.gains.Q=[{q}, {q}, 1.0, 1.0]", f"controller.robust.eps0={eps0:g}"]})
    return rows


# The input matrix each scale gives at home, no run needed (group ``scale``): the eigenvalues of M_ref M(q)^-1 K,
# 1 on every joint direction where the loop gain is the reference's. At home for each scale (damping_frequency 0:
# the mass alone), and for the matrix scale over the reference's range too (q at its lower and upper corner).
SCALES = ("per_unit_inertia", "per_unit_inverse_inertia", "per_unit_mass_matrix")


def scale_rows() -> list[dict]:
    from afofc_drake.diagrams.references import reference_envelope
    from afofc_drake.loop import make_output_feedback_diagram
    from afofc_drake.models.robots import mass_matrix_at
    from afofc_drake.scenario import load_scenario

    rows = []
    for arm, plant in ARMS.items():
        row = {"base": arm}
        for source in SCALES:
            scenario = load_scenario("arm-output-feedback", [plant, f"controller.joint_scale.source={source}",
                                                             "controller.joint_scale.damping_frequency=0",
                                                             "controller.joint_scale.posture=centre"])
            loop = make_output_feedback_diagram(scenario)
            gain = loop.subsystem("controller_law").scale  # K (n x n) [-], diag(k) for a per-joint scale
            ref = scenario.controller.joint_scale.reference_inertia
            home = np.asarray(scenario.home)
            plant_system = loop.subsystem("plant")
            ev = np.linalg.eigvals(ref * np.linalg.solve(mass_matrix_at(plant_system, home), gain)).real
            row[source] = [float(ev.min()), float(ev.max())]
            if source == "per_unit_mass_matrix":
                envelope = reference_envelope(scenario.reference, scenario.plant)
                corners = [np.linalg.eigvals(ref * np.linalg.solve(mass_matrix_at(plant_system, q), gain)).real
                           for q in (envelope.q_min, envelope.q_max)]
                row["mass_matrix_over_range"] = [float(min(c.min() for c in corners)),
                                                 float(max(c.max() for c in corners))]
        rows.append(row)
    return rows


def scale_markdown(rows: list[dict]) -> str:
    lines = [("| arm | k_j = M_jj / M_ref | k_j = 1 / (M^-1)_jj / M_ref | K = M(q_home) / M_ref | K, at the "
              "reference's corners |"), "|---|---|---|---|---|"]
    for r in rows:
        cells = [f"{r[key][0]:.2f} to {r[key][1]:.2f}" for key in (*SCALES, "mass_matrix_over_range")]
        lines.append(f"| {r['base']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


GROUPS = {"cause": lambda: _before(cause_rows()), "panda": lambda: _before(panda_rows()),
          "two-link": lambda: _before(two_link_rows()), "front": lambda: _before(front_rows()),
          "shipped": shipped_rows, "scale": scale_rows}


def smoothness(t: np.ndarray, tau: np.ndarray, steady_start: float, tick: float) -> dict:
    """Per joint, over t >= steady_start: the share of power above CUTOFF, the largest rate, the TV per second."""
    window = t >= steady_start - 1e-12
    x = tau[window] - tau[window].mean(axis=0)
    power = np.abs(np.fft.rfft(x, axis=0)) ** 2
    f = np.fft.rfftfreq(x.shape[0], d=tick)
    total = power[f > 0].sum(axis=0)
    share = np.where(total > 0, power[f > CUTOFF].sum(axis=0) / np.where(total > 0, total, 1.0), 0.0)
    steps = np.abs(np.diff(tau[window], axis=0))
    length = float(t[window][-1] - t[window][0])
    return {"chatter_share": share.tolist(), "torque_rate": (steps.max(axis=0) / tick).tolist(),
            "torque_tv_per_s": (steps.sum(axis=0) / length).tolist()}


def run_row(row: dict) -> dict:
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation.run import simulate

    overrides = list(row["set"])
    scenario = load_scenario(row["preset"], overrides)
    tick = scenario.sampling.period or 0.001
    if not any(word.startswith("log_period=") for word in overrides):
        overrides.append(f"log_period={tick:g}")
    scenario = load_scenario(row["preset"], overrides)
    start = time.perf_counter()
    result = simulate(scenario, wall_budget=WALL_BUDGET)
    wall = time.perf_counter() - start
    a, m = result.arrays, result.to_dict()
    tau = a.get("tau_applied", a["tau"])
    limits = np.asarray(m["effort_limits"], dtype=float)
    peak = np.asarray(m["peak_applied_torque"], dtype=float)
    out = {**row, "status": m["status"], "wall_s": round(wall, 1),
           "steady_rms_error": m["steady_rms_error"], "time_at_bound": m["time_at_bound"],
           "peak_over_effort_limit": float(np.max(peak[np.isfinite(limits)] / limits[np.isfinite(limits)]))
           if np.any(np.isfinite(limits)) else None,  # None: the arm declares no effort limit
           "tick": tick}
    out.update(smoothness(a["t"], tau, scenario.steady_start, scenario.log_period) if m["status"] == "ok" else {})
    return out


def _range(values, scale=1.0, digits=0) -> str:
    lo, hi = min(values) * scale, max(values) * scale
    return f"{lo:.{digits}f}" if f"{lo:.{digits}f}" == f"{hi:.{digits}f}" else f"{lo:.{digits}f} to {hi:.{digits}f}"


def _ratio(value) -> str:
    return "no limit" if value is None or value == 0 else f"{value:.2f}"  # 0: a row cached before None was written


def markdown(rows: list[dict]) -> str:
    lines = [("| arm, preset | case | worst steady RMS [rad] | power above 20 Hz, per joint [%] | largest torque rate "
             "[N m/s] | TV [N m/s] | time at budget, worst joint [%] | peak / effort limit |"),
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {r['base']} | {r['case']} | {r['status']} | | | | | |")
            continue
        share = r["chatter_share"]
        mark = "" if max(share) <= CHATTER_SHARE else " **chatters**"
        bound = [b for b in r["time_at_bound"] if not math.isnan(b)]
        lines.append(f"| {r['base']} | {r['case']} | {max(r['steady_rms_error']):.4f} | {_range(share, 100)}{mark} | "
                     f"{max(r['torque_rate']):.3g} | {max(r['torque_tv_per_s']):.3g} | "
                     f"{100 * max(bound) if bound else 0:.0f} | {_ratio(r['peak_over_effort_limit'])} |")
    return "\n".join(lines) + "\n"


def knee_markdown(rows: list[dict]) -> str:
    """Per arm (and 2-DOF condition), the front's knee: the row that tracks best among those that do not chatter
    (every joint's share <= CHATTER_SHARE), beside the row that tracks best at all."""
    header = ("| arm | knee: best tracking without chatter | worst steady RMS [rad] | worst share [%] | "
              "best tracking at all | worst steady RMS [rad] | worst share [%] |")
    lines = [header, "|---|---|---|---|---|---|---|"]
    bases = {}
    for r in rows:
        if r["status"] == "ok":
            base = r["base"] if r["base"] != "2-DOF" else f"2-DOF, {r['case'].split(', ')[-1]}"
            bases.setdefault(base, []).append(r)
    for base, runs in bases.items():
        smooth = [r for r in runs if max(r["chatter_share"]) <= CHATTER_SHARE]
        best = min(runs, key=lambda r: max(r["steady_rms_error"]))
        knee = min(smooth, key=lambda r: max(r["steady_rms_error"])) if smooth else None
        cells = (f"{knee['case']} | {max(knee['steady_rms_error']):.4f} | {100 * max(knee['chatter_share']):.1f}"
                 if knee else "none | | ")
        lines.append(f"| {base} | {cells} | {best['case']} | {max(best['steady_rms_error']):.4f} | "
                     f"{100 * max(best['chatter_share']):.1f} |")
    return "\n".join(lines) + "\n"


def write(group: str, rows: list[dict], command: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    if group == "front":
        (OUT / "knee.md").write_text(knee_markdown(rows) + f"\nMade by `{command}`, from front.json.\n")
    (OUT / f"{group}.json").write_text(json.dumps(rows, indent=1) + "\n")
    with open(OUT / f"{group}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["base", "case", "preset", "set", "status", "worst_steady_rms_error", "worst_chatter_share",
                    "least_chatter_share", "largest_torque_rate", "largest_torque_tv_per_s", "worst_time_at_bound",
                    "peak_over_effort_limit", "wall_s"])
        for r in rows:
            ok = r["status"] == "ok"
            bound = [b for b in r["time_at_bound"] if not math.isnan(b)]
            w.writerow([r["base"], r["case"], r["preset"], " ".join(r["set"]), r["status"],
                        max(r["steady_rms_error"]), max(r["chatter_share"]) if ok else "",
                        min(r["chatter_share"]) if ok else "", max(r["torque_rate"]) if ok else "",
                        max(r["torque_tv_per_s"]) if ok else "", max(bound) if bound else "",
                        r["peak_over_effort_limit"], r["wall_s"]])
    (OUT / f"{group}.md").write_text(markdown(rows) + f"\nMade by `{command}`.\n")


def _key(row: dict) -> str:
    """The scenario a row runs, as its YAML: a preset edited since a row was cached runs again."""
    from afofc_drake.scenario import dump_scenario, load_scenario

    return dump_scenario(load_scenario(row["preset"], list(row["set"])))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--only", nargs="+", choices=sorted(GROUPS), default=sorted(GROUPS))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    for group in args.only:
        if group == "scale":  # no runs: the input matrix at home from each scale
            rows = scale_rows()
            OUT.mkdir(parents=True, exist_ok=True)
            (OUT / "scale.json").write_text(json.dumps(rows, indent=1) + "\n")
            (OUT / "scale.md").write_text(scale_markdown(rows) + "\nMade by `python research/chatter_study.py --only "
                                          "scale`: the eigenvalues of M_ref M(q)^-1 K, lowest to highest.\n")
            continue
        rows = GROUPS[group]()
        start = time.perf_counter()
        cache_file = OUT / f".{group}-cache.json"  # rows already run (the same scenario): a rerun resumes
        cache = json.loads(cache_file.read_text()) if cache_file.exists() else {}
        todo = [r for r in rows if _key(r) not in cache]
        with ProcessPoolExecutor(args.workers) as pool:
            for future in as_completed([pool.submit(run_row, r) for r in todo]):
                r = future.result()
                cache[_key(r)] = r
                OUT.mkdir(parents=True, exist_ok=True)
                cache_file.write_text(json.dumps(cache))
                print(f"{r['base']} | {r['case']}: {r['status']}, rms {max(r['steady_rms_error']):.4g}, share "
                      f"{max(r.get('chatter_share', [float('nan')])):.3f}, rate "
                      f"{max(r.get('torque_rate', [float('nan')])):.4g} ({r['wall_s']} s)", flush=True)
        done = [{**cache[_key(r)], "base": r["base"], "case": r["case"]} for r in rows]
        command = f"python research/chatter_study.py --only {group} --workers {args.workers}"
        write(group, done, command)
        print(f"{group}: {len(done)} runs in {time.perf_counter() - start:.0f} s on {os.cpu_count()} cores",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
