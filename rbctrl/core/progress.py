"""A minimal progress bar on stderr (no dependency), silent when not wanted."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


class Progress:
    """Callable ``progress(done, total)`` printing a one-line bar on stderr.

    Args:
        label: Text in front of the bar.
        enabled: Print nothing when False.
        stream: Output stream (default: stderr).
    """

    def __init__(self, label: str, *, enabled: bool = True, stream=None) -> None:
        self.label = label
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.start = time.perf_counter()
        self._last = -1.0

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if done < total and now - self._last < 0.1:
            return
        self._last = now
        frac = done / max(total, 1)
        bar = "#" * int(30 * frac)
        self.stream.write(
            f"\r{self.label:<24} [{bar:<30}] {done}/{total} {now - self.start:6.1f} s"
        )
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()
