"""Progress bars for long steps, through ``tqdm.auto`` (a widget in notebooks).

Every long step takes ``progress: bool | None``: ``True`` shows a bar, ``False`` shows
none, ``None`` (the default) shows one only when the output stream (stderr) is a terminal,
so logs, pipes and test runs stay silent unless asked. In a notebook without ipywidgets,
tqdm.auto falls back to the text bar; its warning about the missing widget is silenced.
"""

from __future__ import annotations

import sys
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
    """``tqdm.auto.tqdm``, imported on first use (the widget class in a notebook kernel)."""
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

    def __call__(self, done: int, total: int, **postfix) -> None:
        """Show ``done`` of ``total`` (and ``postfix`` values); closes the bar at the end."""
        if not self.enabled:
            return
        if self._bar is None:
            self._bar = _tqdm()(
                total=total, desc=self.label, file=self.stream, unit=self.unit, leave=True
            )
        bar = self._bar
        bar.total = total
        if postfix:
            bar.set_postfix(postfix, refresh=False)
        bar.update(done - bar.n)
        if done >= total:
            self.close()

    def close(self) -> None:
        """Finish the bar (idempotent)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
