"""Figures like the paper's Fig. 1 (Theorem 1) and Fig. 2 (Theorem 2). Matplotlib, Agg backend, PNG."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def _save(fig, path) -> Path:
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_tracking(result, path) -> Path:
    """Per joint: desired (dashed) and actual (solid) position [rad]; control torque [N m]."""
    a, scenario = result.arrays, result.scenario
    n = a["q"].shape[1]
    theorem = "Theorem 1, state feedback" if scenario.feedback == "state" else "Theorem 2, output feedback"
    cols = min(n, 3)  # joints in rows of three, each joint a position panel above a torque panel
    rows = -(-n // cols)
    fig, axes = plt.subplots(2 * rows, cols, figsize=(5.5 * cols, 6.5 * rows), sharex=True, squeeze=False)
    for j in range(n, rows * cols):  # empty slots of the last row
        r, c = divmod(j, cols)
        axes[2 * r, c].set_visible(False)
        axes[2 * r + 1, c].set_visible(False)
    for j in range(n):
        r, c = divmod(j, cols)
        ax = axes[2 * r, c]
        ax.plot(a["t"], a["q_desired"][:, j], "k--", lw=1.2, label="desired")
        ax.plot(a["t"], a["q"][:, j], "b-", lw=1.2, label="actual")
        ax.set_ylabel(f"q{j + 1} [rad]")
        ax.set_title(f"joint {j + 1}: steady RMS error {result.metrics['steady_rms_error'][j]:.3g} rad")
        ax.legend(loc="lower left", fontsize=8)
        ax.grid(alpha=0.3)
        ax = axes[2 * r + 1, c]
        ax.plot(a["t"], a["tau"][:, j], "r-", lw=1.0)
        ax.set_ylabel(f"tau{j + 1} [N m]")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{scenario.description or 'afofc run'} ({theorem})", fontsize=10)
    return _save(fig, path)


def plot_recovery(recovery, path) -> Path:
    """Log-log plot of max_t |q_OF - q_SF| against eps, per joint, with the fitted slope."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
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

    fig, ax = plt.subplots(figsize=(max(6.0, 0.25 * len(rows) + 3), 4.5))
    names = [r["run"] for r in rows]
    worst = np.array([max(float(r[f"steady_rms_q{j + 1}"]) for j in range(num_joints)) if r["status"] == "ok"
                      else np.nan for r in rows])
    x = np.arange(len(rows))
    ok = np.isfinite(worst) & (worst > 0)
    ax.semilogy(x[ok], worst[ok], "o", color="tab:blue", label="ok")
    top = np.nanmax(worst[ok]) * 2 if ok.any() else 1.0
    for status, marker, color in (("failed", "x", "tab:red"), ("timeout", "s", "tab:orange")):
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
