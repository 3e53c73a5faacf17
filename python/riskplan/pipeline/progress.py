"""Progress of the pipeline's stages: a live bar per stage on a terminal (rich: counts, elapsed time
and time left), plain lines in a log (a line when a stage starts, every few seconds while it
counts, and when it ends), nothing with ``quiet``.

>>> with StageProgress(stream=sys.stderr) as p:                              # doctest: +SKIP
...     with p.stage("simulate", total=700) as s:
...         s.update(100)
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from typing import IO, Iterator, Optional

__all__ = ["StageProgress", "Stage"]


class Stage:
    """One stage's progress: :meth:`update` with the count done so far (of ``total``), :meth:`note`
    for a message (shown as the stage's current step)."""

    def __init__(self, owner: "StageProgress", name: str, total: Optional[int]):
        self._owner, self.name, self.total = owner, name, total
        self.done = 0
        self.start = time.monotonic()
        self._last_line = self.start
        self._task = None

    def update(self, done: int, total: Optional[int] = None) -> None:
        if total is not None:
            self.total = total
        self.done = done
        self._owner._update(self)

    def note(self, message: str) -> None:
        self._owner._note(self, message)

    @property
    def elapsed_s(self) -> float:
        return time.monotonic() - self.start


class StageProgress:
    """The progress display of a pipeline run. ``live`` (default: whether ``stream`` is a terminal)
    chooses rich's bars over plain lines; ``quiet`` shows nothing."""

    def __init__(self, stream: Optional[IO[str]] = None, *, live: Optional[bool] = None, quiet: bool = False,
                 interval_s: float = 5.0):
        self.stream = sys.stderr if stream is None else stream
        self.quiet = quiet
        self.live = (not quiet) and (self.stream.isatty() if live is None else live)
        self.interval_s = interval_s
        self._rich = None

    def __enter__(self) -> "StageProgress":
        if self.live:
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress, SpinnerColumn, TextColumn,
                                       TimeElapsedColumn, TimeRemainingColumn)

            self._rich = Progress(SpinnerColumn(), TextColumn("{task.description:<10}"), BarColumn(),
                                  MofNCompleteColumn(), TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                                  TextColumn("{task.fields[note]}"), console=Console(file=self.stream),
                                  transient=False)
            self._rich.start()
        return self

    def __exit__(self, *exc) -> None:
        if self._rich is not None:
            self._rich.stop()
            self._rich = None

    def _line(self, text: str) -> None:
        if not self.quiet:
            print(text, file=self.stream, flush=True)

    @contextmanager
    def stage(self, name: str, total: Optional[int] = None, *, skipped: bool = False,
              reason: str = "") -> Iterator[Stage]:
        """A stage: shown while the ``with`` body runs; ``skipped`` shows it as not run (its inputs
        have not changed) and the body should do nothing."""
        s = Stage(self, name, total)
        if skipped:
            self._skip(s, reason)
            yield s
            return
        if self._rich is not None:
            s._task = self._rich.add_task(name, total=total, note="")
        else:
            self._line(f"[{name}] started" + (f" ({total} to do)" if total else ""))
        try:
            yield s
        except BaseException:
            if self._rich is not None:
                self._rich.update(s._task, note="[red]stopped")
            else:
                self._line(f"[{name}] stopped after {s.elapsed_s:.1f} s")
            raise
        if self._rich is not None:
            t = self._rich.tasks[[x.id for x in self._rich.tasks].index(s._task)]
            self._rich.update(s._task, total=t.total if t.total is not None else 1,
                              completed=t.total if t.total is not None else 1, note="done")
        else:
            count = f", {s.done}/{s.total}" if s.total else ""
            self._line(f"[{name}] done in {s.elapsed_s:.1f} s{count}")

    def _skip(self, s: Stage, reason: str) -> None:
        why = reason or "inputs unchanged"
        if self._rich is not None:
            self._rich.add_task(s.name, total=1, completed=1, note=f"skipped ({why})")
        else:
            self._line(f"[{s.name}] skipped ({why})")

    def _update(self, s: Stage) -> None:
        if self._rich is not None:
            self._rich.update(s._task, completed=s.done, total=s.total)
            return
        now = time.monotonic()
        if now - s._last_line >= self.interval_s and s.total:
            s._last_line = now
            rate = s.done / max(s.elapsed_s, 1e-9)
            left = (s.total - s.done) / rate if rate > 0 else float("nan")
            self._line(f"[{s.name}] {s.done}/{s.total}, {s.elapsed_s:.0f} s, ~{left:.0f} s left")

    def _note(self, s: Stage, message: str) -> None:
        if self._rich is not None:
            self._rich.update(s._task, note=message)
        else:
            self._line(f"[{s.name}] {message}")
