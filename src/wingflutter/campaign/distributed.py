"""Dask execution of sweep chunks, on this machine or on an existing cluster.

Without a scheduler address a :class:`distributed.LocalCluster` of single-threaded worker
processes is started (one per CPU by default); with ``tcp://HOST:PORT`` the run connects to
that scheduler. Each chunk is one task with a deterministic key, computed by the pure function
:func:`wingflutter.campaign.runner.compute_chunk`. On a local cluster the worker writes the chunk
file atomically itself; on a remote cluster (no shared file system assumed) the table is
returned to this process, which writes it. Either way tasks are idempotent: when a worker dies
the scheduler reruns its tasks elsewhere (Dask's ``allowed-failures``), a rerun rewrites the same
bytes, and the run costs only time. At most ``2 x workers`` chunks are in flight, which keeps the
memory of a run bounded by the chunk size.
"""

from __future__ import annotations

import contextlib
import logging
import os
import time

from wingflutter.core.validate import InputError

RETRIES = 2
CONNECT_TIMEOUT = 10
TRIM_THRESHOLD = 64 * 1024 * 1024


def chunk_task(index: int, definition, chunk_size: int, delay: float = 0.0, store=None):
    """Compute one chunk on a worker (``delay`` [s] slows tasks down for failure tests).

    With ``store`` (a :class:`~wingflutter.campaign.runner.ChunkStore` on a file system the
    workers share) the worker writes the chunk file atomically and returns its row count;
    otherwise it returns the table for the client to write.
    """
    from wingflutter.campaign.runner import compute_chunk

    if delay > 0.0:
        time.sleep(delay)
    frame = compute_chunk(definition, index, chunk_size)
    if store is None:
        return frame
    store.write(index, frame)
    return len(frame)


@contextlib.contextmanager
def open_client(scheduler: str | None = None, n_workers: int | None = None):
    """A :class:`distributed.Client` for ``scheduler`` or for a new local process cluster."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise InputError("Dask is not installed: pip install 'wingflutter[scale]', or run with --local") from None
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"--scheduler {scheduler!r}: cannot connect ({exc})") from None
        try:
            yield client
        finally:
            client.close()
        return
    import dask

    workers = n_workers or os.cpu_count() or 1
    # Dask's nannies default to MALLOC_TRIM_THRESHOLD_=64 KiB, which returns every freed block
    # temporary to the OS and doubles the cost of the element-wise solver; the chunk size, not
    # the allocator, bounds memory here.
    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ", {}), "MALLOC_TRIM_THRESHOLD_": TRIM_THRESHOLD}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": environ}), \
            LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                         silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        warm_up(client)
        yield client


def _import_engine() -> bool:
    import pandas  # noqa: F401
    import pyarrow.parquet  # noqa: F401

    import wingflutter.campaign.runner  # noqa: F401

    return True


def warm_up(client) -> None:
    """Import the engine, pandas and pyarrow on every worker (about a second each, paid once)."""
    client.run(_import_engine)


def shares_files(client) -> bool:
    """True when the workers run on this machine (a LocalCluster), so they can write chunk files."""
    try:
        from distributed import LocalCluster
    except ImportError:  # pragma: no cover
        return False
    return isinstance(getattr(client, "cluster", None), LocalCluster)


def run_chunks(client, definition, chunk_ids, chunk_size: int, finished, *, store=None, delay: float = 0.0) -> None:
    """Compute ``chunk_ids`` on ``client``'s cluster, calling ``finished(index, result)`` for each.

    ``result`` is the chunk table, or its row count when the workers wrote the file themselves
    (``store`` given and :func:`shares_files`). A sliding window of ``2 x workers`` tasks bounds
    memory; results arrive in completion order.
    """
    from distributed import as_completed

    workers = max(1, len(client.scheduler_info().get("workers", {})))
    window = 2 * workers
    definition_ref = client.scatter(definition, broadcast=True)
    worker_store = store if store is not None and shares_files(client) else None
    tag = f"wingflutter-chunk-{definition.digest()[:16]}-{chunk_size}-{'w' if worker_store else 'c'}"
    pending = list(chunk_ids)[::-1]

    def submit():
        index = pending.pop()
        return client.submit(chunk_task, index, definition_ref, chunk_size, delay, worker_store, key=f"{tag}-{index}",
                             retries=RETRIES)

    futures = as_completed([submit() for _ in range(min(window, len(pending)))], with_results=True)
    for future, result in futures:
        index = int(future.key.rsplit("-", 1)[1])
        finished(index, result)
        future.release()
        if pending:
            futures.add(submit())
