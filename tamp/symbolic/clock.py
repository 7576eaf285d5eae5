"""A solve's deadline on the wall clock and, when the budget gives one, on the process's CPU clock.

CPU time does not depend on how busy the machine is, so a CPU budget passes or fails the same
problem the same way under load; the wall budget bounds how long a person waits.
"""

from __future__ import annotations

import time

from ..sdk import Budget


class Deadline:
    def __init__(self, budget: Budget):
        self.budget = budget
        self.wall = time.perf_counter() + budget.seconds
        self.cpu = None if budget.cpu_seconds is None else time.process_time() + budget.cpu_seconds

    def passed(self) -> bool:
        return time.perf_counter() > self.wall or (self.cpu is not None and time.process_time() > self.cpu)

    def check(self, what: str) -> None:
        """Raise ``TimeoutError`` naming ``what`` and the clock that ran out."""
        if time.perf_counter() > self.wall:
            raise TimeoutError(f"{what} exceeded the time budget ({self.budget.seconds:g} s)")
        if self.cpu is not None and time.process_time() > self.cpu:
            raise TimeoutError(f"{what} exceeded the CPU budget ({self.budget.cpu_seconds:g} CPU-s)")
