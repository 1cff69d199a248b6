# Copyright 2026 X4 testbed emulator contributors. Apache-2.0.
"""Lateness of real-time events against their ideal wall-clock instants (pure numpy)."""
import numpy as np


class Lateness:
    """
    Collect how late periodic wall-clock events were [ns]; summarize in ms.

    ``record(late_ns)`` is the hot path (one list append).  ``summary()`` gives the count,
    p50 / p99 / max lateness [ms], how many events were late by more than ``period_ns``
    and whether real time was kept (no such event).
    """

    def __init__(self, period_ns):
        self.period_ns = int(period_ns)
        self.values = []

    def record(self, late_ns):
        """Add one event's lateness [ns] (negative: early)."""
        self.values.append(late_ns)

    def summary(self) -> dict:
        """Return the JSON-able digest of the events (see the class docstring)."""
        if not self.values:
            return {'events': 0}
        v = np.asarray(self.values, dtype=float) / 1e6
        late = int(np.sum(v > self.period_ns / 1e6))
        return {'events': len(v), 'period_ms': self.period_ns / 1e6,
                'p50_ms': round(float(np.percentile(v, 50)), 4),
                'p99_ms': round(float(np.percentile(v, 99)), 4),
                'max_ms': round(float(v.max()), 4), 'late_by_more_than_a_period': late,
                'real_time_kept': late == 0}
