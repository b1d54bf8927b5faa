"""Tracking, torque and smoothness metrics of a run's arrays, per joint, typed where they are measured
(``outcome.Metrics`` and its sections), so that a run's figures are one type from here to its metrics.json."""

import dataclasses
import math

import numpy as np

from afofc_drake.simulation.outcome import Metrics, Smoothness, ThetaRange


def _per_joint_rms(err: np.ndarray) -> list[float]:
    if err.shape[0] == 0:  # a run that stopped before the window: no figure, not a zero
        return [float("nan")] * err.shape[1]
    return np.sqrt(np.mean(err**2, axis=0)).tolist()


def _per_joint_max(values: np.ndarray) -> list[float]:
    if values.shape[0] == 0:
        return [float("nan")] * values.shape[1]
    return np.max(np.abs(values), axis=0).tolist()


def compute_metrics(arrays: dict[str, np.ndarray], steady_start: float) -> Metrics:
    """Tracking and torque metrics per joint [rad, N m]; steady over t >= steady_start; the fuzzy law's theta
    range where the run logged it."""
    err = arrays["q_desired"] - arrays["q"]
    steady = arrays["t"] >= steady_start
    theta = None
    if "theta_min" in arrays and arrays["t"].size:  # the fuzzy controller's parameters
        theta = ThetaRange(theta_min=float(arrays["theta_min"].min()), theta_max=float(arrays["theta_max"].max()),
                           theta_s_final=float(arrays["theta_s"][-1]))
    return Metrics(rms_error=_per_joint_rms(err), max_error=_per_joint_max(err),
                   steady_rms_error=_per_joint_rms(err[steady]), steady_max_error=_per_joint_max(err[steady]),
                   peak_torque=_per_joint_max(arrays["tau"]), peak_applied_torque=_per_joint_max(arrays["tau_applied"]),
                   theta=theta)


@dataclasses.dataclass
class LimitFlags:
    """Where a run sits at its limits (``limit_flags``)."""

    time_at_bound: list[float]  # [-] per joint, the share of the steady window at the controller's bound (NaN: none)
    warnings: list[str]  # one line each: a joint at its bound, a reference over a joint's position limits


def window_worst_rms(t: np.ndarray, err: np.ndarray, start: float, end: float) -> float:
    """[rad] the worst joint's RMS of ``err`` (samples x joints) over the samples with start <= t <= end (a
    study's running objective, reference period by reference period); NaN where the window holds none."""
    return float(max(_per_joint_rms(err[(t >= start) & (t <= end)])))


def steady_samples_at_most(steady_start: float, duration: float, log_period: float) -> int:
    """An upper bound on how many logged samples fall in the steady window [steady_start, duration] (one a
    ``log_period``, with one to spare at each end for rounding)."""
    return math.floor((duration - steady_start) / log_period) + 3


def steady_rms_lower_bound(t: np.ndarray, err: np.ndarray, steady_start: float, most_samples: int) -> float:
    """[rad] the least the worst joint's steady RMS error (``compute_metrics``) can end at, from the samples logged
    so far (``err``: samples x joints): the samples still to come add squares >= 0 and the window holds at most
    ``most_samples`` (``steady_samples_at_most``), so max_j sqrt(sum of e_j^2 so far / most_samples) <= the final
    figure, at every time of the run. 0 before the window starts."""
    steady = err[t >= steady_start]
    if steady.shape[0] == 0:
        return 0.0
    return float(np.sqrt(np.max(np.sum(steady**2, axis=0)) / most_samples))


AT_BOUND_SHARE = 0.2  # [-] a joint whose |tau| sits at its budget this share of the steady window is flagged
AT_BOUND_TOLERANCE = 1e-3  # [-] |tau_j| >= (1 - this) x its bound counts as at the bound


def limit_flags(arrays: dict[str, np.ndarray], steady_start: float, joint_bound, lower, upper) -> LimitFlags:
    """Where a run sits at its limits: per joint, the share of the steady window (t >= steady_start) that |tau_j|
    spends at the controller's own bound ``joint_bound`` [N m] (NaN where it keeps none), and the warnings: a
    joint at its bound for more than ``AT_BOUND_SHARE`` of that window, and a reference that reaches a joint's
    position limit (``lower``, ``upper`` [rad]; a joint with lower >= upper has none: an exporter's ``<limit
    lower="0" upper="0">``, as in double_pendulum_simple, reads as [0, 0]). A run with warnings can still read
    "ok"."""
    bound = np.asarray(joint_bound, dtype=float)
    steady = arrays["t"] >= steady_start
    tau = np.abs(arrays["tau"][steady])
    share = np.full(bound.size, np.nan)
    finite = np.isfinite(bound)
    if tau.shape[0]:
        share[finite] = np.mean(tau[:, finite] >= (1 - AT_BOUND_TOLERANCE) * bound[finite], axis=0)
    warnings = [f"joint {j + 1} sits at its torque budget ({bound[j]:.3g} N m) {100 * share[j]:.0f} % of the "
                f"steady window: it needs more than the controller may give"
                for j in range(bound.size) if share[j] > AT_BOUND_SHARE]
    q_desired = arrays["q_desired"]
    if q_desired.shape[0]:
        reach_low, reach_high = q_desired.min(axis=0), q_desired.max(axis=0)
        for j in range(q_desired.shape[1]):
            if lower[j] < upper[j] and (reach_low[j] < lower[j] or reach_high[j] > upper[j]):
                warnings.append(f"the reference takes joint {j + 1} over its position limits: it swings over "
                                f"[{reach_low[j]:.3g}, {reach_high[j]:.3g}] rad, the joint's range is "
                                f"[{lower[j]:.3g}, {upper[j]:.3g}] rad")
    return LimitFlags(time_at_bound=share.tolist(), warnings=warnings)


# Smoothness of the torque the plant receives, per joint, on uniform samples (the control tick of a sampled loop,
# the log period of a continuous one) over the steady window: chatter shows as power far above the task's
# frequencies, as a large rate and as a large total variation.


def chatter_share(tau: np.ndarray, period: float, cutoff: float) -> list[float]:
    """[-] per joint (columns of ``tau``, uniform samples ``period`` [s] apart): the share of the mean-removed
    signal's power at frequencies above ``cutoff`` [Hz], sum |X_k|^2 over f_k > cutoff / sum over f_k > 0 (X the
    real FFT). NaN with fewer than two samples, or where no frequency of the sampling lies above the cutoff (it
    cannot be seen); 0 where the torque is constant."""
    n_samples, n = tau.shape
    if n_samples < 2:
        return [float("nan")] * n
    f = np.fft.rfftfreq(n_samples, period)
    if not np.any(f > cutoff):
        return [float("nan")] * n
    power = np.abs(np.fft.rfft(tau - tau.mean(axis=0), axis=0)) ** 2
    total = power[f > 0].sum(axis=0)
    high = power[f > cutoff].sum(axis=0)
    # Relative to the signal's own size: a constant torque leaves rounding noise only, which is no chatter.
    scale = np.maximum(np.abs(tau).max(axis=0), 1e-300) ** 2 * n_samples**2
    return [float(h / t) if t > 1e-24 * s else 0.0 for h, t, s in zip(high, total, scale)]


def max_torque_rate(tau: np.ndarray, period: float) -> list[float]:
    """[N m/s] per joint: max_k |tau_k+1 - tau_k| / ``period``; NaN with fewer than two samples."""
    if tau.shape[0] < 2:
        return [float("nan")] * tau.shape[1]
    return (np.max(np.abs(np.diff(tau, axis=0)), axis=0) / period).tolist()


def total_variation_per_s(tau: np.ndarray, period: float) -> list[float]:
    """[N m/s] per joint: sum_k |tau_k+1 - tau_k| over the samples' span, (samples - 1) x ``period``; NaN with
    fewer than two samples."""
    if tau.shape[0] < 2:
        return [float("nan")] * tau.shape[1]
    return (np.sum(np.abs(np.diff(tau, axis=0)), axis=0) / ((tau.shape[0] - 1) * period)).tolist()


def torque_rate_quantile(tau: np.ndarray, period: float, share: float) -> list[float]:
    """[N m/s] per joint: the ``share`` quantile of |tau_k+1 - tau_k| / ``period`` over the samples (the rate that
    ``share`` of the ticks stay within); NaN with fewer than two samples."""
    if tau.shape[0] < 2:
        return [float("nan")] * tau.shape[1]
    return (np.quantile(np.abs(np.diff(tau, axis=0)), share, axis=0, method="inverted_cdf") / period).tolist()


def smoothness_metrics(t: np.ndarray, tau: np.ndarray, period: float, steady_start: float, cutoff: float,
                       warn_share: float, rate_limit, rate_share: float) -> tuple[Smoothness, list[str]]:
    """The torque's smoothness of its samples ``tau`` (samples x joints, at times ``t``, ``period`` [s] apart), per
    joint: over the steady window (t >= ``steady_start``) the chatter share above ``cutoff`` [Hz]
    (``chatter_share``), the largest torque rate and the total variation per second [N m/s]; over the whole run,
    start included (what an arm's driver sees), the chatter share and the ``rate_share`` quantile of the torque
    rate [N m/s], against ``rate_limit`` [N m/s] (n); the sample period [s] and the cut-off [Hz] used. With it, a
    warning for each joint whose steady or whole-run share passes ``warn_share``, or whose whole-run rate quantile
    passes its limit."""
    window = tau[t >= steady_start]
    share = chatter_share(window, period, cutoff)
    run_share = chatter_share(tau, period, cutoff)
    run_rate = torque_rate_quantile(tau, period, rate_share)
    limit = [float(v) for v in rate_limit]
    warnings = [f"joint {j + 1} chatters: {100 * s:.0f} % of its steady torque's power lies above {cutoff:g} Hz "
                f"(more than {100 * warn_share:g} %)" for j, s in enumerate(share) if s > warn_share]
    warnings += [f"joint {j + 1} chatters over the run: {100 * s:.0f} % of its torque's power, start included, lies "
                 f"above {cutoff:g} Hz (more than {100 * warn_share:g} %)"
                 for j, s in enumerate(run_share) if s > warn_share and not share[j] > warn_share]
    warnings += [f"joint {j + 1}'s torque rate passes its limit: {100 * rate_share:g} % of the ticks within "
                 f"{r:.3g} N m/s, above {limit[j]:.3g} N m/s" for j, r in enumerate(run_rate) if r > limit[j]]
    return Smoothness(chatter_share=share, max_torque_rate=max_torque_rate(window, period),
                      torque_tv_per_s=total_variation_per_s(window, period), torque_sample_period=float(period),
                      chatter_cutoff=float(cutoff), run_chatter_share=run_share, run_torque_rate=run_rate,
                      torque_rate_limit=limit, rate_share=float(rate_share)), warnings


def lost_bounds(bound: float, lower=None, upper=None, share: float = 0.0) -> np.ndarray | float:
    """[rad] the tracking error past which each joint is lost: ``bound``, or ``share`` x its range where that is
    smaller (a joint without limits, or ``share`` 0, keeps ``bound``)."""
    if lower is None or upper is None or share == 0:
        return bound
    span = np.asarray(upper, dtype=float) - np.asarray(lower, dtype=float)
    return np.where(np.isfinite(span), np.minimum(bound, share * span), bound)


def lost_joints(arrays: dict[str, np.ndarray], bound) -> list[tuple[int, float, float, float]]:
    """(joint, its largest |q_d - q| [rad], the time [s] it first passed its bound, that bound [rad]) of each joint
    whose tracking error passes ``bound`` [rad] (one for every joint, or one each: ``lost_bounds``) anywhere in the
    run: the arm is lost, whatever the run's end."""
    err = np.abs(arrays["q_desired"] - arrays["q"])
    if err.shape[0] == 0:
        return []
    bounds = np.broadcast_to(np.asarray(bound, dtype=float), err.shape[1:])
    lost = []
    for j in range(err.shape[1]):
        over = np.flatnonzero(err[:, j] > bounds[j])
        if over.size:
            lost.append((j, float(err[:, j].max()), float(arrays["t"][over[0]]), float(bounds[j])))
    return lost
