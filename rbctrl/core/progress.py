"""Progress bars for long steps, through ``tqdm.auto`` (a widget in notebooks).

Every long step takes ``progress: bool | None``: ``True`` shows a bar, ``False`` shows
none, ``None`` (the default) shows one only when the output stream (stderr) is a terminal,
so logs, pipes and test runs stay silent unless asked. In a notebook without ipywidgets,
tqdm.auto falls back to the text bar; its warning about the missing widget is silenced.

Honest bars: the clock starts when the :class:`Progress` is made (the work starts), not at
the first report, so a loop that reports once at its end shows its real rate; ``start``
draws the bar at 0 before the first chunk; a loop that ends early (a cutting-plane design
converging in round 1 of 7) closes its bar at 100 % of the work it did.
"""

from __future__ import annotations

import sys
import time
import warnings

__all__ = ["Progress", "progress_enabled"]


def progress_enabled(progress: bool | None, stream=None) -> bool:
    """Whether to show a bar: ``progress`` itself, or for ``None`` whether ``stream``
    (default stderr) is a terminal."""
    if progress is not None:
        return bool(progress)
    stream = stream if stream is not None else sys.stderr
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty()) if isatty is not None else False
    except ValueError:  # a closed stream
        return False


def _tqdm():
    """``tqdm.auto.tqdm``, imported on first use (the widget class in a notebook kernel);
    without IPython loaded, the text bar that tqdm.auto would pick, from ``tqdm.std`` (not
    importing asyncio for tqdm.auto's async iteration, which no bar here uses)."""
    if "IPython" not in sys.modules:
        from tqdm.std import tqdm as text_bar

        return text_bar
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="IProgress not found")
        from tqdm.auto import tqdm
    return tqdm


class Progress:
    """Callable ``progress(done, total)`` driving one tqdm bar (created on the first call).

    Args:
        label: Text in front of the bar.
        enabled: True, False or None (see :func:`progress_enabled`).
        stream: Output stream (default: stderr).
        unit: What is counted ("it", "plant", "round", ...).
    """

    def __init__(
        self, label: str, *, enabled: bool | None = None, stream=None, unit: str = "it"
    ) -> None:
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = progress_enabled(enabled, self.stream)
        self.unit = unit
        self._bar = None
        self._t0 = time.time()  # tqdm's clock: the work starts now

    def start(self, total: int) -> None:
        """Draw the bar at 0 of ``total`` now (before the first chunk of work ends)."""
        self._t0 = time.time()
        self(0, total)

    def _make(self, total: int):
        bar = _tqdm()(total=total, desc=self.label, file=self.stream, unit=self.unit, leave=True)
        bar.start_t = bar.last_print_t = self._t0
        return bar

    def __call__(self, done: int, total: int, **postfix) -> None:
        """Show ``done`` of ``total`` (and ``postfix`` values); closes the bar at the end."""
        if not self.enabled:
            return
        if self._bar is None:
            self._bar = self._make(total)
        bar = self._bar
        bar.total = total
        if postfix:
            bar.set_postfix(postfix, refresh=False)
        bar.update(done - bar.n)
        if done >= total:
            self.close()

    def close(self, *, complete: bool = True) -> None:
        """Finish the bar (idempotent). ``complete``: the loop is done, so a bar left short
        (the loop ended early) is closed at 100 % of the work done (its total lowered)."""
        if self._bar is not None:
            bar = self._bar
            if complete and bar.n < (bar.total or 0):
                bar.total = bar.n
                bar.refresh()
            bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.close(complete=exc_type is None)
