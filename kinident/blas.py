"""BLAS threading for our small, many-times-repeated products.

The analysis and the pose selection multiply tall, thin matrices (poses × ~30 columns) many
times. A threaded BLAS gains little on them and, on a busy 2-core machine, its spinning threads
made them 24–40× slower (measured: one 3017×17 SVD, 35 ms threaded against 0.8 ms on one
thread). `single_thread_blas()` limits the BLAS to one thread inside the block and restores it
afterwards, through threadpoolctl (the library scikit-learn and scipy use for this).

The BLAS libraries are found once (threadpoolctl's scan of the loaded libraries took 1.5 ms a
call, a tenth of a warm calibration), after numpy's and scipy's are loaded.
"""
from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import wraps

_controller = None


def _blas():
    global _controller
    if _controller is None:
        import scipy.linalg  # noqa: F401  (its BLAS is loaded before the scan; it is in the import floor)
        from threadpoolctl import ThreadpoolController

        _controller = ThreadpoolController()
    return _controller


@contextmanager
def single_thread_blas() -> Iterator[None]:
    with _blas().limit(limits=1, user_api="blas"):
        yield


def one_blas_thread(fn: Callable) -> Callable:
    """`fn` run inside single_thread_blas (for calls whose products are all small: a calibration)."""
    @wraps(fn)
    def run(*args, **kwargs):
        with single_thread_blas():
            return fn(*args, **kwargs)
    return run
