"""BLAS threading for our small, many-times-repeated products.

The analysis and the pose selection multiply tall, thin matrices (poses × ~30 columns) many
times. A threaded BLAS gains little on them and, on a busy 2-core machine, its spinning threads
made them 24–40× slower (measured: one 3017×17 SVD, 35 ms threaded against 0.8 ms on one
thread). `single_thread_blas()` limits the BLAS to one thread inside the block and restores it
afterwards, through threadpoolctl (the library scikit-learn and scipy use for this).
"""
from __future__ import annotations

from contextlib import contextmanager

from threadpoolctl import threadpool_limits


@contextmanager
def single_thread_blas():
    with threadpool_limits(limits=1, user_api="blas"):
        yield
