"""Per-stage timers of a solver step, on the wall clock and the process CPU clock.

A step is timed as ``with timers.step():`` around it and ``with
timers("poisson"):`` around each timed stage; the time between the timed
stages of a step (boundary values, divergence, projection, pressure
update, Courant number) goes to ``rest``.  Each ``with`` reads the two
clocks once on entry and once on exit (about a microsecond).

Examples
--------
>>> tm = _Timers()
>>> with tm.step():
...     with tm("poisson"):
...         pass
>>> tm.steps, tm.poisson >= 0.0, sorted(tm.cpu) == sorted(STAGES)
(1, True, True)
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

__all__ = ["STAGES"]

#: Stages of a step timed by :class:`_Timers` (``body`` is the body-force hook
#: with forming its arguments and adding its forcing; ``rest`` everything else).
STAGES = ("explicit", "body", "helmholtz", "poisson", "rest")


def _clock() -> tuple[float, float]:
    """``(wall, cpu)``: wall-clock time and the CPU time of the process (s)."""
    return _time.perf_counter(), _time.process_time()


class _StepClock:
    """Context of one whole step: opens the clocks, closes ``rest`` and counts the step."""

    __slots__ = ("tm",)

    def __init__(self, tm: _Timers) -> None:
        self.tm = tm

    def __enter__(self) -> _Timers:
        self.tm._mark = _clock()
        return self.tm

    def __exit__(self, exc_type, exc, tb) -> None:
        tm = self.tm
        tm._lap("rest", _clock())
        if exc_type is None:
            tm.steps += 1


@dataclass
class _Timers:
    """Accumulated wall time (s) per stage; ``cpu`` holds the same on the CPU clock.

    ``steps`` counts the steps completed inside :meth:`step`; ``timers(name)``
    is the context of the stage ``name`` (one of :data:`STAGES`).
    """

    explicit: float = 0.0
    helmholtz: float = 0.0
    poisson: float = 0.0
    rest: float = 0.0
    steps: int = 0
    extra: dict = field(default_factory=dict)
    body: float = 0.0
    cpu: dict = field(default_factory=lambda: dict.fromkeys(STAGES, 0.0))

    def __post_init__(self) -> None:
        self._mark = _clock()
        self._stage = "rest"
        self._step = _StepClock(self)

    def reset(self) -> None:
        self.explicit = self.helmholtz = self.poisson = self.rest = self.body = 0.0
        self.steps = 0
        self.cpu = dict.fromkeys(STAGES, 0.0)

    def step(self) -> _StepClock:
        """Context of one step: the time not in a timed stage goes to ``rest``."""
        return self._step

    def __call__(self, stage: str) -> _Timers:
        """Context of the stage ``stage`` (stages do not nest)."""
        self._stage = stage
        return self

    def __enter__(self) -> _Timers:
        self._lap("rest", _clock())
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self._lap(self._stage, _clock())

    def _lap(self, stage: str, now: tuple[float, float]) -> None:
        """Add the time since the last mark to ``stage`` and mark ``now``."""
        w0, c0 = self._mark
        setattr(self, stage, getattr(self, stage) + (now[0] - w0))
        self.cpu[stage] += now[1] - c0
        self._mark = now
