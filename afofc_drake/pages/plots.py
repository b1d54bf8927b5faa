"""Figures like the paper's Fig. 1 (Theorem 1) and Fig. 2 (Theorem 2), as PNG files.

Matplotlib's object API (``Figure``), not pyplot: no backend is chosen and no global state changes, on import
or on a call.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.ticker
from matplotlib.figure import Figure


def _subplots(*grid, figsize, **kwargs):
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(*grid, **kwargs)


def _save(fig, path) -> Path:
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def _joint_grid(n: int, panels: int, panel_height: float, sharex=True):
    """Joints in rows of three, each joint a column of ``panels`` axes, the last row's empty slots hidden.

    Returns the figure, per joint its axes from top to bottom, and the whole grid of axes (panels x rows, columns)."""
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = _subplots(panels * rows, cols, figsize=(5.5 * cols, panel_height * panels * rows), sharex=sharex,
                             squeeze=False)
    per_joint = []
    for j in range(rows * cols):
        r, c = divmod(j, cols)
        column = [axes[panels * r + k, c] for k in range(panels)]
        if j < n:
            per_joint.append(column)
        else:
            for ax in column:
                ax.set_visible(False)
    return fig, per_joint, axes


def plot_tracking(result, path) -> Path:
    """Per joint: desired (dashed) and actual (solid) position [rad]; control torque [N m]."""
    a, scenario = result.arrays, result.scenario
    n = a["q"].shape[1]
    theorem = "Theorem 1, state feedback" if scenario.feedback == "state" else "Theorem 2, output feedback"
    fig, joints, _ = _joint_grid(n, 2, 3.25)
    for j, (ax, torque_ax) in enumerate(joints):  # position panel, then torque panel
        ax.plot(a["t"], a["q_desired"][:, j], "k--", lw=1.2, label="desired")
        ax.plot(a["t"], a["q"][:, j], "b-", lw=1.2, label="actual")
        ax.set_ylabel(f"q{j + 1} [rad]")
        ax.set_title(f"joint {j + 1}: steady RMS error {result.metrics.steady_rms_error[j]:.3g} rad")
        ax.legend(loc="lower left", fontsize=8)
        ax.grid(alpha=0.3)
        torque_ax.plot(a["t"], a["tau"][:, j], "r-", lw=1.0)
        torque_ax.set_ylabel(f"tau{j + 1} [N m]")
        torque_ax.set_xlabel("t [s]")
        torque_ax.grid(alpha=0.3)
    fig.suptitle(f"{scenario.description or 'afofc run'} ({theorem})", fontsize=10)
    return _save(fig, path)


def plot_recovery(recovery, path) -> Path:
    """Log-log plot of max_t |q_OF - q_SF| against eps, per joint, with the fitted slope."""
    fig, ax = _subplots(figsize=(6, 4.5))
    slopes = recovery.loglog_slope()
    for j in range(recovery.max_deviation.shape[1]):
        ax.loglog(recovery.eps, recovery.max_deviation[:, j], "o-", label=f"joint {j + 1} (slope {slopes[j]:.2f})")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xticks(recovery.eps, [f"{e:g}" for e in recovery.eps])
    ax.set_xlabel("observer eps [s]")
    ax.set_ylabel("max_t |q_OF - q_SF| [rad]")
    ax.set_title("Theorem 2: output feedback recovers state feedback as eps -> 0", fontsize=10)
    ax.grid(which="both", alpha=0.3)
    ax.legend()
    return _save(fig, path)


def plot_sweep(rows: list[dict], fields: list[str], num_joints: int, path) -> Path:
    """Worst-joint steady RMS error of every run (log scale); failed and timed-out runs marked at the top."""
    import numpy as np

    from afofc_drake.simulation.status import RunStatus

    fig, ax = _subplots(figsize=(max(6.0, 0.25 * len(rows) + 3), 4.5))
    names = [r["run"] for r in rows]
    worst = np.array([max(float(r[f"steady_rms_q{j + 1}"]) for j in range(num_joints)) if r["status"] == RunStatus.OK
                      else np.nan for r in rows])
    x = np.arange(len(rows))
    ok = np.isfinite(worst) & (worst > 0)
    ax.semilogy(x[ok], worst[ok], "o", color="tab:blue", label=RunStatus.OK.value)
    top = np.nanmax(worst[ok]) * 2 if ok.any() else 1.0
    for status, marker, color in ((RunStatus.FAILED, "x", "tab:red"), (RunStatus.TIMEOUT, "s", "tab:orange")):
        bad = np.array([r["status"] == status for r in rows], dtype=bool)
        if bad.any():
            ax.semilogy(x[bad], np.full(bad.sum(), top), marker, color=color, label=status)
    ax.set_xticks(x, names, rotation=90, fontsize=7)
    ax.set_ylabel("max over joints of steady RMS error [rad]")
    ax.set_title(f"sweep over {', '.join(fields) or 'the base scenario'}: {len(rows)} runs", fontsize=10)
    ax.grid(which="both", alpha=0.3)
    if rows:
        ax.legend(fontsize=8)
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp.png")
    _save(fig, tmp)
    tmp.replace(path)  # never a half-written figure under the real name
    return path


def plot_compare_chart(rows, path) -> Path:
    """Grouped bars: worst-joint steady RMS error per controller (bars) and condition (groups), log scale."""
    import numpy as np


    controllers = list(dict.fromkeys(r.controller for r in rows))
    conditions = list(dict.fromkeys(r.condition for r in rows))
    cell = {(r.controller, r.condition): r.outcome for r in rows}
    fig, ax = _subplots(figsize=(max(8.0, 1.6 * len(conditions)), 5))
    width = 0.8 / len(controllers)
    x = np.arange(len(conditions))
    for i, k in enumerate(controllers):
        values = []
        for c in conditions:
            outcome = cell[(k, c)]
            rms = outcome.metrics.steady_rms_error or [np.nan]
            values.append(max(rms) if outcome.ok else np.nan)
        values = np.maximum(np.array(values, dtype=float), 1e-12)  # an exact cancellation (0) shows at the floor
        ax.bar(x + (i - (len(controllers) - 1) / 2) * width, values, width, label=k)
    ax.set_yscale("log")
    ax.set_xticks(x, conditions, rotation=20, ha="right", fontsize=8)
    ax.set_ylabel("steady RMS error, worse joint [rad]")
    ax.set_title("controllers side by side (missing bar: the run failed)", fontsize=10)
    ax.grid(axis="y", which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, path)


def plot_nominal_errors(results: dict, path) -> Path:
    """Tracking error q_d - q of every controller's nominal run, per joint, log scale."""
    import numpy as np

    n = max((r.arrays["q"].shape[1] for r in results.values()), default=2)
    fig, axes = _subplots(n, 1, figsize=(10, 3.2 * n), sharex=True, squeeze=False)
    for name, result in results.items():
        err = np.abs(result.arrays["q_desired"] - result.arrays["q"])
        for j in range(err.shape[1]):
            axes[j, 0].semilogy(result.arrays["t"], np.maximum(err[:, j], 1e-12), lw=1.0, label=name)
    for j in range(n):
        axes[j, 0].set_ylabel(f"|e1_{j + 1}| [rad]")
        axes[j, 0].grid(which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("nominal tracking error of every controller (floor 1e-12)", fontsize=10)
    return _save(fig, path)


def plot_payload_errors(results: dict, at_time: float, path) -> Path:
    """|q_d - q| of every controller around the payload's step (from 1 s before it to 4 s after), per joint."""
    import numpy as np

    n = max((r.arrays["q"].shape[1] for r in results.values()), default=2)
    fig, axes = _subplots(n, 1, figsize=(10, 2.6 * n), sharex=True, squeeze=False)
    for name, result in results.items():
        t = result.arrays["t"]
        window = (t >= at_time - 1.0) & (t <= at_time + 4.0)
        err = np.abs(result.arrays["q_desired"] - result.arrays["q"])[window]
        for j in range(err.shape[1]):
            axes[j, 0].semilogy(t[window], np.maximum(err[:, j], 1e-12), lw=1.0, label=name)
    for j in range(n):
        axes[j, 0].axvline(at_time, color="k", lw=0.8, ls="--")
        axes[j, 0].set_ylabel(f"|e1_{j + 1}| [rad]")
        axes[j, 0].grid(which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7, ncol=2)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"tracking error around the payload's step at t = {at_time:g} s (dashed)", fontsize=10)
    return _save(fig, path)


def plot_errors(result, path) -> Path:
    """Per joint: |q_d - q| on a log scale; under output feedback also v_hat against the true q'."""
    import numpy as np

    a, n = result.arrays, result.arrays["q"].shape[1]
    observer = "v_hat" in a
    fig, joints, axes = _joint_grid(n, 2 if observer else 1, 3.4)
    for j, column in enumerate(joints):
        ax = column[0]
        ax.semilogy(a["t"], np.maximum(np.abs(a["q_desired"][:, j] - a["q"][:, j]), 1e-12), "b-", lw=0.9)
        ax.set_ylabel(f"|e1_{j + 1}| [rad]")
        ax.set_title(f"joint {j + 1}: tracking error (floor 1e-12)", fontsize=9)
        ax.grid(which="both", alpha=0.3)
        if observer:
            ax = column[1]
            ax.plot(a["t"], a["v"][:, j], "k-", lw=1.2, label="true q'")
            ax.plot(a["t"], a["v_hat"][:, j], "r--", lw=0.9, label="v_hat = q_d' - e2_hat")
            ax.set_ylabel(f"q{j + 1}' [rad/s]")
            ax.legend(fontsize=7, loc="lower left")
            ax.grid(alpha=0.3)
        axes[-1, j % axes.shape[1]].set_xlabel("t [s]")
    title = "tracking error" + (" and the observer's velocity estimate" if observer else "")
    fig.suptitle(f"{result.scenario.description or 'afofc run'}: {title}", fontsize=10)
    return _save(fig, path)


def plot_torque_smoothness(result, path) -> Path:
    """Per joint, the torque the plant receives as the smoothness metrics read it (every tick of a sampled loop):
    the last second of the steady window, and the steady window's amplitude spectrum (log-log) with the chatter
    cut-off dashed. Chatter is a band in the first and power right of the cut-off in the second."""
    import numpy as np

    from afofc_drake.simulation.finish import torque_samples

    t, tau, period = torque_samples(result.arrays, result.scenario)
    steady = t >= result.scenario.steady_start
    t, tau = t[steady], tau[steady]
    n = tau.shape[1]
    cutoff = result.scenario.smoothness.cutoff
    share = result.metrics.joint("chatter_share", n)
    fig, joints, _ = _joint_grid(n, 2, 2.8, sharex="row")
    zoom = t >= (t[-1] - 1.0 if t.size else 0.0)
    f = np.fft.rfftfreq(t.size, period)[1:]
    amplitude = 2 * np.abs(np.fft.rfft(tau - tau.mean(axis=0), axis=0))[1:] / max(t.size, 1)
    for j, (ax, spectrum_ax) in enumerate(joints):
        ax.plot(t[zoom], tau[zoom, j], "r-", lw=0.8)
        ax.set_title(f"joint {j + 1}: {100 * share[j]:.1f} % of the power above {cutoff:g} Hz", fontsize=9)
        ax.set_ylabel(f"tau{j + 1} [N m]")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        if f.size:
            spectrum_ax.loglog(f, np.maximum(amplitude[:, j], 1e-12), "k-", lw=0.7)
        spectrum_ax.axvline(cutoff, color="tab:red", ls="--", lw=1.0)
        spectrum_ax.set_ylabel(f"|tau{j + 1}| [N m]")
        spectrum_ax.set_xlabel("f [Hz]")
        spectrum_ax.grid(which="both", alpha=0.3)
    fig.suptitle(f"{result.scenario.description or 'afofc run'}: the torque the plant receives, sampled every "
                 f"{1000 * period:g} ms: the steady window's last second, and its spectrum (floor 1e-12)", fontsize=10)
    return _save(fig, path)


def plot_frame_path(result, path) -> Path:
    """A task-space run: the frame's path against the target's, seen from above (x, y) and from the side (x, z)
    [m], and the position error |p - p_target| [mm] against time."""
    import numpy as np

    a, task = result.arrays, result.metrics.task_space
    fig, (top, side, error) = _subplots(1, 3, figsize=(15, 4.4))
    for ax, (i, k) in ((top, (0, 1)), (side, (0, 2))):
        ax.plot(a["frame_target"][:, i], a["frame_target"][:, k], "k--", lw=1.2, label="target")
        ax.plot(a["frame_position"][:, i], a["frame_position"][:, k], "b-", lw=0.9, label="frame")
        ax.set_xlabel("xyz"[i] + " [m]")
        ax.set_ylabel("xyz"[k] + " [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=8, loc="lower left")
        ax.grid(alpha=0.3)
    top.set_title("from above")
    side.set_title("from the side")
    error.plot(a["t"], 1e3 * np.linalg.norm(a["frame_position"] - a["frame_target"], axis=1), "b-", lw=0.9)
    error.axvline(result.scenario.steady_start, color="k", lw=0.8, ls=":")
    error.set_xlabel("t [s]")
    error.set_ylabel("position error [mm]")
    error.set_title(f"steady RMS {1e3 * task.frame_error_steady_rms:.3g} mm, max "
                    f"{1e3 * task.frame_error_steady_max:.3g} mm", fontsize=9)
    error.grid(alpha=0.3)
    fig.suptitle(f"{result.scenario.description or 'afofc run'}: {task.frame} against its target path",
                 fontsize=10)
    return _save(fig, path)
