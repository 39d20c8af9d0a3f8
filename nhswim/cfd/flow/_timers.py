"""Per-stage timers of a solver step, on the wall clock and the process CPU clock."""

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


@dataclass
class _Timers:
    """Accumulated wall time (s) per stage; ``cpu`` holds the same on the CPU clock."""

    explicit: float = 0.0
    helmholtz: float = 0.0
    poisson: float = 0.0
    rest: float = 0.0
    steps: int = 0
    extra: dict = field(default_factory=dict)
    body: float = 0.0
    cpu: dict = field(default_factory=lambda: dict.fromkeys(STAGES, 0.0))

    def reset(self) -> None:
        self.explicit = self.helmholtz = self.poisson = self.rest = self.body = 0.0
        self.steps = 0
        self.cpu = dict.fromkeys(STAGES, 0.0)

    def add(self, marks: list[tuple[float, float]], stages: tuple[str, ...]) -> None:
        """Add the intervals between successive clock ``marks`` to ``stages``."""
        for k, name in enumerate(stages):
            dw = marks[k + 1][0] - marks[k][0]
            setattr(self, name, getattr(self, name) + dw)
            self.cpu[name] += marks[k + 1][1] - marks[k][1]
        self.steps += 1
