"""Dask execution of sweep chunks on an existing cluster (the ``distributed`` extra).

``wingflutter sweep --scheduler tcp://HOST:PORT`` connects to that scheduler; without it a sweep
runs on the embedded engine (:mod:`wingflutter.campaign.pool`), which needs no Dask. Each chunk is
one task with a deterministic key, computed by the pure function
:func:`wingflutter.campaign.runner.compute_chunk`. When the workers share this machine's file
system (a :class:`distributed.LocalCluster` client, in tests) the worker writes the chunk file
atomically itself; on a remote cluster (no shared file system assumed) the table is returned to
this process, which writes it. Either way tasks are idempotent: when a worker dies the scheduler
reruns its tasks elsewhere (Dask's ``allowed-failures``), a rerun rewrites the same bytes, and
the run costs only time. At most ``2 x workers`` chunks are in flight, which keeps the memory of
a run bounded by the chunk size.

When the last worker dies, or the scheduler, Dask cancels the futures (the sweep definition,
scattered to the workers, is lost with them). The run then waits for the cluster to have a worker
again (a nanny restarts one in seconds), scatters the definition anew and submits the lost chunks
again: it costs only time. When the losses are not made good within :data:`RECOVERY_TIMEOUT`
(no worker or scheduler back, or none that completes a chunk before it is lost too), the run stops
with :class:`~wingflutter.campaign.pool.WorkerDied`: one line saying that the finished chunks are
kept and ``--resume`` continues.
"""

from __future__ import annotations

import asyncio
import collections
import contextlib
import logging
import signal
import threading
import time
from urllib.parse import urlsplit

from wingflutter.campaign.pool import WorkerDied
from wingflutter.core.validate import InputError

RETRIES = 2
CONNECT_TIMEOUT = 10
# How long a run waits for a worker once its cluster has none, or for a lost scheduler to come
# back: a nanny restarts a dead worker within seconds and an adaptive cluster adds one within a
# minute; past this the run stops with its finished chunks kept.
RECOVERY_TIMEOUT = 60.0
# How often a waiting run checks that its cluster still has a worker [s].
POLL_SECONDS = 0.5


def chunk_task(index: int, definition, chunk_size: int, delay: float = 0.0, store=None):
    """Compute one chunk on a worker (``delay`` [s] slows tasks down for failure tests).

    With ``store`` (a :class:`~wingflutter.campaign.store.ChunkStore` on a file system the
    workers share) the worker writes the chunk file atomically and returns its
    :class:`~wingflutter.campaign.store.ChunkRecord`; otherwise it returns the table for the
    client to write.
    """
    from wingflutter.campaign.runner import compute_chunk

    if delay > 0.0:
        time.sleep(delay)
    frame = compute_chunk(definition, index, chunk_size)
    return frame if store is None else store.write(index, frame)


@contextlib.contextmanager
def open_client(scheduler: str):
    """A :class:`distributed.Client` connected to the Dask scheduler at ``scheduler``.

    Raises :class:`InputError` when Dask is not installed or the scheduler cannot be reached,
    before the run writes anything.
    """
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"--scheduler {scheduler!r} needs Dask: pip install 'wingflutter[distributed]' "
                         "(without --scheduler the sweep runs on this machine's cores)") from None
    try:
        urlsplit(scheduler if "://" in scheduler else f"tcp://{scheduler}").port
    except ValueError as exc:
        raise InputError(f"--scheduler {scheduler!r}: not a scheduler address ({exc})") from None
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"--scheduler {scheduler!r}: cannot connect ({exc})") from None
    try:
        yield client
    finally:
        client.close()


def shares_files(client) -> bool:
    """True when the workers run on this machine (a LocalCluster), so they can write chunk files."""
    try:
        from distributed import LocalCluster
    except ImportError:  # pragma: no cover
        return False
    return isinstance(getattr(client, "cluster", None), LocalCluster)


def run_chunks(client, definition, chunk_ids, chunk_size: int, finished, *, store=None, delay: float = 0.0) -> None:
    """Compute ``chunk_ids`` on ``client``'s cluster, calling ``finished(index, result)`` for each.

    ``result`` is the chunk table, or the record of its file when the workers wrote it themselves
    (``store`` given and :func:`shares_files`). A sliding window of ``2 x workers`` tasks (the
    workers the cluster has at each refill) bounds memory; results arrive in completion order.

    Raises
    ------
    WorkerDied
        The cluster lost its workers or its scheduler for good (see the module docstring).
    """
    from concurrent.futures import CancelledError

    worker_store = store if store is not None and shares_files(client) else None
    tag = f"wingflutter-chunk-{definition.digest()[:16]}-{chunk_size}-{'w' if worker_store else 'c'}"
    pending = collections.deque(chunk_ids)
    running: dict = {}
    scattered = client.scatter(definition, broadcast=True, hash=False)
    attempt, deadline = 0, None

    def fill() -> None:
        # The window follows the workers the cluster has now: a batch system's jobs (dask-jobqueue)
        # or an adaptive cluster bring workers after the run has started.
        window = 2 * max(1, _worker_count(client) or 0)
        while pending and len(running) < window:
            index = pending.popleft()
            # Each attempt after a loss has its own keys: the lost ones may still be known as cancelled.
            future = client.submit(chunk_task, index, scattered, chunk_size, delay, worker_store,
                                   key=f"{tag}-{index}-{attempt}", retries=RETRIES)
            running[future] = index

    with _ctrl_c_noted():
        try:
            fill()
            idle_since = None
            while running:
                ready = _settled(running)
                if not ready:
                    idle_since = _check_workers(client, idle_since)
                    continue
                idle_since = None
                lost = []
                for future in ready:
                    index = running.pop(future)
                    if future.status == "error":
                        _raise_task_error(future, index)
                    try:
                        if future.status != "finished":
                            # Cancelled or lost: its worker, the scattered definition or the scheduler is gone.
                            raise CancelledError
                        result = future.result()  # a finished result can still be lost with its worker
                    except CancelledError:
                        lost.append(index)
                        continue
                    finished(index, result)
                    future.release()
                    deadline = None
                if lost:
                    # The losses since the last finished chunk must be made good within RECOVERY_TIMEOUT.
                    if deadline is None:
                        deadline = time.monotonic() + RECOVERY_TIMEOUT
                    _wait_for_cluster(client, deadline)
                    scattered = client.scatter(definition, broadcast=True, hash=False)
                    attempt += 1
                    pending.extendleft(reversed(lost))
                fill()
        finally:
            with contextlib.suppress(Exception):
                client.cancel(list(running))


@contextlib.contextmanager
def _ctrl_c_noted():
    """Report a Ctrl-C (SIGINT) during a Dask run as an interruption.

    Dask's client can take the KeyboardInterrupt for a lost scheduler and cancel every future; the
    run would then end with the message of a lost cluster. A WorkerDied raised after a Ctrl-C is
    therefore turned back into the KeyboardInterrupt.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted = {"hit": False}
    previous = signal.getsignal(signal.SIGINT)

    def note(signum, frame):
        noted["hit"] = True
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, note)
    try:
        yield
    except WorkerDied:
        if noted["hit"]:
            raise KeyboardInterrupt from None
        raise
    finally:
        signal.signal(signal.SIGINT, previous)


def _settled(running) -> list:
    """The futures of ``running`` no longer pending, after waiting up to :data:`POLL_SECONDS` for one."""
    from distributed import wait
    from distributed.client import FuturesCancelledError

    try:
        wait(list(running), timeout=POLL_SECONDS, return_when="FIRST_COMPLETED")
    except (TimeoutError, asyncio.TimeoutError, FuturesCancelledError):
        pass  # the statuses tell what happened
    return [future for future in running if future.status != "pending"]


def _raise_task_error(future, index: int) -> None:
    """Re-raise a chunk task's error here; one whose workers kept dying is a :class:`WorkerDied`."""
    from distributed import KilledWorker

    error = future.exception()
    if isinstance(error, KilledWorker):
        raise WorkerDied(f"chunk {index} killed Dask workers {RETRIES + 1} times or more (out of memory? try a smaller "
                         "--chunk-size); the finished chunks are kept: rerun with --resume")
    future.result()


def _worker_count(client) -> int | None:
    """Workers the scheduler knows, or None when this client has lost its scheduler."""
    if client.status != "running":
        return None
    try:
        return len(client.scheduler_info().get("workers", {}))
    except (OSError, TimeoutError, asyncio.TimeoutError, RuntimeError):
        return None


def _check_workers(client, idle_since: float | None) -> float | None:
    """While chunks wait: the time since the cluster last had a worker (None while it has one).

    Raises :class:`WorkerDied` once that exceeds :data:`RECOVERY_TIMEOUT`.
    """
    if _worker_count(client):
        return None
    now = time.monotonic()
    if idle_since is None:
        return now
    if now - idle_since > RECOVERY_TIMEOUT:
        raise WorkerDied(_lost_message(client))
    return idle_since


def _wait_for_cluster(client, deadline: float) -> None:
    """Return once the scheduler is reachable with a worker; :class:`WorkerDied` past ``deadline`` (monotonic)."""
    # This run reports a scheduler it cannot get back in its own one line; Dask's client would
    # also log its failed reconnection.
    log = logging.getLogger("distributed.client")
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        while not _worker_count(client):
            if client.status in ("closing", "closed") or time.monotonic() > deadline:
                raise WorkerDied(_lost_message(client))
            time.sleep(POLL_SECONDS)
    finally:
        log.setLevel(level)


def _lost_message(client) -> str:
    if client.status != "running":
        what = "lost its scheduler and none came back"
    elif not _worker_count(client):
        what = "lost its workers and none came back"
    else:
        what = "kept losing its workers, and no chunk was completed"
    return f"the Dask cluster {what} within {RECOVERY_TIMEOUT:g} s; the finished chunks are kept: rerun with --resume"
