"""The one progress protocol of every study, on one terminal line."""

import sys
import time


class Progress:
    """The one progress protocol of every study: a count, the statuses so far, a note and an ETA on one
    terminal line (one line per run when not a tty). A study calls ``start(total, already)`` once, then
    ``update(run, status, note)`` as each run finishes; ``say(line)`` prints a line of its own."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr
        self.start(0)

    def start(self, total: int, already: int = 0) -> None:
        self.total, self.done, self.already = total, already, already
        self.counts: dict[str, int] = {}
        self.started = time.perf_counter()

    def update(self, run: str, status: str, note: str = "") -> None:
        self.done += 1
        self.counts[status] = self.counts.get(status, 0) + 1
        elapsed = time.perf_counter() - self.started
        finished_here = self.done - self.already
        eta = elapsed / finished_here * max(self.total - self.done, 0)
        width = 24
        filled = int(width * min(self.done, self.total) / max(self.total, 1))
        statuses = " ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))
        line = (f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} ({statuses}) "
                f"last {run}: {status}{', ' + note if note else ''}, ETA {eta:.0f} s")
        print(line, end="\r" if self._tty() and self.done < self.total else "\n", file=self.stream, flush=True)

    def say(self, line: str) -> None:
        print(line, file=self.stream, flush=True)

    def _tty(self) -> bool:
        return getattr(self.stream, "isatty", lambda: False)()
