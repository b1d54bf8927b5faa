"""The LCM processes' timing, typed (``Metrics.timing``): the arm's command bookkeeping (``ArmTiming``), the
controller's compute and lateness (``ControllerTiming``), each duration as a ``TimingHistogram``, and what the
loop asked of the system for its tick (``RealtimeSetup``, a ``Grant`` each). Here, below the processes, so that
``Metrics`` holds them; ``hardware.realtime`` asks for the grants and fills them. Each reads and writes the nested
mapping ``metrics.json`` has always had under ``"timing"``."""

from __future__ import annotations

import dataclasses

import numpy as np

# [us] the histograms' bin edges: fine below a tick (1000 us), then coarse; the last bin takes everything above.
EDGES_US = (0, 25, 50, 75, 100, 125, 150, 200, 250, 300, 400, 500, 750, 1000, 1500, 2000, 5000, 10000, float("inf"))


@dataclasses.dataclass
class Grant:
    """One thing asked of the system: whether it was granted, and what (or why not)."""

    name: str  # "sched_fifo", "mlockall", "affinity", "cpu_dma_latency", "gc"
    granted: bool
    detail: str  # e.g. "priority 80", "CPU 1 of {0, 1}", or the refusal's reason

    def line(self) -> str:
        return f"{self.name}: {'yes' if self.granted else 'no'} ({self.detail})"


@dataclasses.dataclass
class RealtimeSetup:
    """What was asked for the loop, and what it got (``grants``, in the order asked); ``latency_request``: the open
    /dev/cpu_dma_latency whose request holds while it stays open (None: none held)."""

    grants: list[Grant]
    latency_request: int | None = dataclasses.field(default=None, repr=False, compare=False)

    def lines(self) -> list[str]:
        return [grant.line() for grant in self.grants]

    def to_dict(self) -> dict:
        return {grant.name: {"granted": grant.granted, "detail": grant.detail} for grant in self.grants}

    @classmethod
    def from_dict(cls, data: dict | None) -> RealtimeSetup | None:
        if data is None:
            return None
        return cls([Grant(name, g["granted"], g["detail"]) for name, g in data.items()])


@dataclasses.dataclass
class TimingHistogram:
    """A duration's distribution over the ticks [us]: ``counts[i]`` samples in [edges_us[i], edges_us[i + 1])."""

    edges_us: list[float]
    counts: list[int]
    count: int
    p50_us: float | None
    p99_us: float | None
    max_us: float | None

    @classmethod
    def of(cls, samples_s) -> TimingHistogram:
        x = np.asarray(samples_s, dtype=float) * 1e6
        counts, _ = np.histogram(x, bins=np.asarray(EDGES_US))
        if x.size == 0:
            return cls(list(EDGES_US), counts.tolist(), 0, None, None, None)
        return cls(list(EDGES_US), counts.tolist(), int(x.size), float(np.percentile(x, 50)),
                   float(np.percentile(x, 99)), float(x.max()))

    def to_dict(self) -> dict:
        # JSON has no infinity: the last edge is written as null (no upper bound).
        return {**dataclasses.asdict(self), "edges_us": [e if np.isfinite(e) else None for e in self.edges_us]}

    @classmethod
    def from_dict(cls, data: dict) -> TimingHistogram:
        return cls(**{**data, "edges_us": [float("inf") if e is None else e for e in data["edges_us"]]})

    def summary(self) -> str:
        if not self.count:
            return "no samples"
        return f"p50 {self.p50_us:.0f}, p99 {self.p99_us:.0f}, max {self.max_us:.0f} us ({self.count} ticks)"

    def bars(self) -> str:
        """One line: each non-empty bin as ``[lo, hi) count``."""
        cells = []
        for lo, hi, c in zip(self.edges_us, self.edges_us[1:], self.counts):
            if c:
                cells.append(f"[{lo:g}, {'inf' if not np.isfinite(hi) else f'{hi:g}'}) {c}")
        return ", ".join(cells) if cells else "empty"


@dataclasses.dataclass
class ArmTiming:
    """The arm's side of the loop over LCM (``afofc arm``): the commands it applied, missed, rejected and clamped,
    the round trip of each tick's own command, and the realtime grants (None: none asked)."""

    ticks: int  # the ticks applied
    command_age_ticks: dict[str, int]  # the acting command's age [ticks] -> how many ticks ("0": its own)
    command_age_max_ticks: int | None
    missed_commands: int  # ticks whose own command had not come when the tick was applied
    missed_share: float
    late_commands: int  # valid commands that came after their own tick had passed
    rejected_commands: dict[str, int]  # reason (arm_process.REJECTIONS) -> count; none reached the plant
    # As libfranka counts them: a tick with no fresh command reuses the last (lost).
    lost_commands: int
    longest_lost_run: int
    command_latency: TimingHistogram  # realtime: its tick's start -> its own command in
    realtime: RealtimeSetup | None
    clamped_commands: int  # commands with a torque beyond the effort limit (clamped)
    rate_limited_ticks: int
    # realtime: ticks whose work ended more than half a tick after the next tick's time (the arm's process held);
    # at each the arm's clock slips to now, as a real arm's is never held by its host: ``clock_slip`` [s] in all.
    tick_overruns: int
    clock_slip: float


@dataclasses.dataclass
class ControllerTiming:
    """The controller's side (``afofc control``): per tick answered, status in -> command out (wall and CPU time),
    command out -> the tick's update done (wall), how late after its tick's time the command went out, the statuses
    missed and ignored, the realtime grants."""

    compute: TimingHistogram
    compute_cpu: TimingHistogram
    update: TimingHistogram
    lateness: TimingHistogram
    statuses_answered: int
    statuses_missed: int  # ticks whose status never came
    missed_share: float
    ignored_statuses: dict[str, int]  # reason -> count
    realtime: RealtimeSetup | None


_HISTOGRAMS = ("command_latency", "compute", "compute_cpu", "update", "lateness")


def timing_to_dict(timing: ArmTiming | ControllerTiming) -> dict:
    """The nested mapping under ``"timing"``, in the fields' order."""
    out = {}
    for field in dataclasses.fields(timing):
        value = getattr(timing, field.name)
        if isinstance(value, (TimingHistogram, RealtimeSetup)):
            value = value.to_dict()
        elif isinstance(value, dict):
            value = dict(value)  # a copy: the file's mapping is not the result's
        out[field.name] = value
    return out


def timing_from_dict(data) -> ArmTiming | ControllerTiming | None:
    """The process' timing from its mapping; None for one that is neither's whole set of keys (an older file's,
    which ``Metrics`` keeps as read)."""
    if not isinstance(data, dict):
        return None
    for kind in (ArmTiming, ControllerTiming):
        if set(data) == {f.name for f in dataclasses.fields(kind)}:
            values = dict(data)
            for name in _HISTOGRAMS:
                if name in values:
                    values[name] = TimingHistogram.from_dict(values[name])
            values["realtime"] = RealtimeSetup.from_dict(values["realtime"])
            return kind(**values)
    return None
