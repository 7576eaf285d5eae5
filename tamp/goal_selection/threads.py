"""Single-threaded BLAS for the kind's many small matrix products.

On a shared machine, multithreaded BLAS on 60 x 42 matrices spends its time synchronising threads:
the bandwidth fit measured 40 times slower with threads than without. ``threadpoolctl`` ships
with scikit-learn; without it this is a no-op.
"""

from __future__ import annotations

import contextlib
from typing import ContextManager


def single_thread() -> ContextManager:
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - scikit-learn brings it
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")
