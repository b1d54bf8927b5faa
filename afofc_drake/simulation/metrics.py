"""Tracking and torque metrics of a run's arrays, per joint."""

import numpy as np


def _per_joint_rms(err: np.ndarray) -> list[float]:
    if err.shape[0] == 0:  # a run that stopped before the window: no figure, not a zero
        return [float("nan")] * err.shape[1]
    return np.sqrt(np.mean(err**2, axis=0)).tolist()


def _per_joint_max(values: np.ndarray) -> list[float]:
    if values.shape[0] == 0:
        return [float("nan")] * values.shape[1]
    return np.max(np.abs(values), axis=0).tolist()


def compute_metrics(arrays: dict[str, np.ndarray], steady_start: float) -> dict:
    """Tracking and torque metrics per joint [rad, N m]; steady over t >= steady_start."""
    err = arrays["q_desired"] - arrays["q"]
    steady = arrays["t"] >= steady_start
    metrics = {
        "rms_error": _per_joint_rms(err),
        "max_error": _per_joint_max(err),
        "steady_rms_error": _per_joint_rms(err[steady]),
        "steady_max_error": _per_joint_max(err[steady]),
        "peak_torque": _per_joint_max(arrays["tau"]),
        "peak_applied_torque": _per_joint_max(arrays["tau_applied"]),
        # sum_k |tau_k+1 - tau_k| / duration, at the log period: a chattering figure
        "torque_tv_per_s": (np.sum(np.abs(np.diff(arrays["tau"], axis=0)), axis=0)
                            / max(float(arrays["t"][-1] - arrays["t"][0]), 1e-12)).tolist()
        if arrays["t"].size > 1 else [float("nan")] * arrays["tau"].shape[1],
    }
    if "theta_min" in arrays and arrays["t"].size:  # the fuzzy controller's parameters
        metrics.update({
            "theta_min": float(arrays["theta_min"].min()),
            "theta_max": float(arrays["theta_max"].max()),
            "theta_s_final": float(arrays["theta_s"][-1]),
        })
    return metrics
