"""The documented sweep behind the `tuned-*` presets (output feedback, model-free, phi_g0 = 1).

Run: .venv/bin/python benchmarks/sweep_tuned.py [--quick]
Prints one row per candidate: steady RMS error per joint [rad] over t >= 8 s, peak |tau| [N m],
real-time factor, and whether it meets the target (steady RMS <= 0.02 rad on each joint,
|tau| <= 250 N m). Runs on all cores (multiprocessing).

Fixed across the sweep, with the reason:
- fuzzy box [-145, 145], robust box [-95, 95], delta 5: S = S1 + S2 = 150 + 100 = 250 N m, the
  torque budget; joint 1 needs ~160 N m at the reference's peak acceleration (8 rad/s^2 against an
  inertia up to 20 kg m^2), which the paper's [-10, 10] cannot deliver. The wider boundary layer
  (paper: 0.1) slows the projection's relaxation time delta / |rate|, which under high gains is the
  stiffest mode of the loop; it leaves the metrics unchanged to 4 digits and saves steps.
- Gs = 3e5: theta_s then reaches its bound within the first transient instead of over many seconds.
Swept: Q = diag(a, a, 1, 1) (the sliding surface s = B^T P e has slope a KD / (KP + a) [1/s]),
the fuzzy gain Gd, the robust boundary layer eps0 and the observer eps.
"""

import itertools
import sys
from multiprocessing import Pool

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

TARGET_RMS, TARGET_TORQUE = 0.02, 250.0
FIXED = ["controller.fuzzy.lo=-145", "controller.fuzzy.hi=145", "controller.fuzzy.delta=5", "controller.robust.lo=-95", "controller.robust.hi=95", "controller.robust.delta=5",
         "controller.robust.gamma=3.0e5"]


def grid(quick: bool):
    if quick:
        return [["controller.gains.Q=[30, 30, 1, 1]", f"controller.fuzzy.gamma={g}", "controller.robust.eps0=0.002", "observer.eps=0.0025"]
                for g in (3e4, 3e5, 3e6)]
    axes = itertools.product([1, 30, 100], [3e4, 3e5, 3e6], [0.002, 0.005], [0.0025, 0.005])
    return [[f"controller.gains.Q=[{a}, {a}, 1, 1]", f"controller.fuzzy.gamma={g}", f"controller.robust.eps0={e0}", f"observer.eps={e}"]
            for a, g, e0, e in axes]


def run(overrides):
    m = simulate(load_scenario("paper-output-feedback", FIXED + overrides)).to_dict()
    ok = max(m["steady_rms_error"]) <= TARGET_RMS and max(m["peak_torque"]) <= TARGET_TORQUE
    return overrides, m["steady_rms_error"], m["peak_torque"], m["real_time_factor"], ok


def main():
    quick = "--quick" in sys.argv
    print(f"{'candidate':<78}{'steady RMS [rad]':>20}{'peak tau [N m]':>18}{'RTF':>7}  target")
    with Pool() as pool:
        for overrides, rms, peak, rtf, ok in pool.imap(run, grid(quick)):
            print(f"{' '.join(overrides):<78}{rms[0]:10.4f}{rms[1]:10.4f}{peak[0]:9.0f}{peak[1]:9.0f}{rtf:7.2f}  "
                  f"{'meets' if ok else '-'}", flush=True)


if __name__ == "__main__":
    main()
