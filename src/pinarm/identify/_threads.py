"""Small dense linear algebra runs faster on one BLAS thread: :func:`one_blas_thread`."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Limit BLAS/LAPACK to one thread inside the block (with threadpoolctl, when installed).

    Identification multiplies and factors matrices of tens of columns thousands of times; there
    a BLAS thread pool only adds hand-offs, and on a machine whose cores are busy each call waits
    for a core (measured: a 600 × 48 SVD 100× slower with two threads on a loaded 2-core
    machine, ``benchmarks/identify_speed.py``). Without threadpoolctl nothing changes.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield
