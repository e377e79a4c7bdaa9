"""Where a study's points run: in this process, on a local process pool, or on a Dask cluster.

:func:`run_tasks` takes a picklable module-level function and ``(key, payload)``
pairs and yields ``(key, result, error)`` as each task finishes (in completion
order, not submission order). A task that raises is yielded with the error
text and the others go on. Closing the generator early (a caller that stops
after *k* results) cancels what has not started.

* ``jobs = 1`` and no scheduler: in this process, in order (deterministic, for tests);
* ``jobs > 1`` (default: the machine's cores): :class:`concurrent.futures.ProcessPoolExecutor`, whose workers
  end when the sweep's process dies (even by SIGKILL, which runs no clean-up): on Linux the kernel kills them
  (``PR_SET_PDEATHSIG``), and everywhere a watchdog thread in each worker exits it within a second once
  its parent is gone (:func:`_worker_init`);
* ``scheduler = "tcp://host:port"`` (or a ``dask.distributed.Client``): the same tasks
  on a Dask distributed cluster. ``dask.distributed`` is imported only then (the
  ``dist`` extra: ``pip install 'fvthermal[dist]'``); the workers need fvthermal
  installed. The connection is tried once with a short timeout
  (:func:`connect`): an unreachable scheduler is a clear error within seconds,
  before anything is started.
"""

from __future__ import annotations

import os

from ..errors import FvthermalError

__all__ = ["connect", "run_tasks", "error_text"]


def error_text(exc: BaseException) -> str:
    """One line: ``Type: message`` (fvthermal's own errors without the type, they name the field)."""
    from ..errors import FvthermalError as _E

    msg = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    return msg if isinstance(exc, _E) and msg else f"{type(exc).__name__}: {msg}" if msg else type(exc).__name__


def connect(address: str, timeout: float = 5.0):
    """A :class:`dask.distributed.Client` on ``address``; :class:`FvthermalError` within ~``timeout`` s if unreachable."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise FvthermalError(f"--scheduler {address}: dask.distributed is not installed; "
                             "pip install 'fvthermal[dist]' (or 'dask[distributed]')") from None
    if not isinstance(address, str) or "://" not in address:
        raise FvthermalError(f"--scheduler {address!r}: allowed an address such as tcp://host:8786")
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise FvthermalError(f"--scheduler {address}: unreachable within {timeout:g} s ({error_text(exc)}); nothing started") from None


def _serial(fn, tasks):
    for key, payload in tasks:
        try:
            yield key, fn(payload), None
        except Exception as exc:  # noqa: BLE001 - a failed task is reported, the others go on
            yield key, None, error_text(exc)


def _parent_gone(parent_pid: int, ppid0: int) -> bool:
    if os.getppid() != ppid0:  # re-parented: the process that started this worker is gone
        return True
    try:
        os.kill(parent_pid, 0)
    except ProcessLookupError:
        return True
    except OSError:
        pass
    return False


def _watch_parent(parent_pid: int, ppid0: int, period: float) -> None:
    import time

    while not _parent_gone(parent_pid, ppid0):
        time.sleep(period)
    os._exit(1)  # the sweep died: this worker's result has nobody to go to


def _worker_init(parent_pid: int, period: float = 0.5) -> None:
    """In each pool worker: end with the sweep's process ``parent_pid`` (a SIGKILLed local sweep left its
    workers running for minutes, one at 10 GB). Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)``, so the kernel kills the
    worker when its parent exits; everywhere: a daemon thread polling the parent every ``period`` s."""
    import signal
    import sys
    import threading

    ppid0 = os.getppid()
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if _parent_gone(parent_pid, ppid0):  # died before the prctl: nothing would signal us
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid, ppid0, period), name="fvthermal-parent-watch",
                     daemon=True).start()


def _pool(fn, tasks, jobs):
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ex = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init, initargs=(os.getpid(),))
    try:
        futs = {ex.submit(fn, payload): key for key, payload in tasks}
        for f in as_completed(futs):
            exc = f.exception()
            yield (futs[f], None, error_text(exc)) if exc is not None else (futs[f], f.result(), None)
    finally:
        ex.shutdown(wait=True, cancel_futures=True)


def _dask(fn, tasks, client):
    from dask.distributed import as_completed

    futs = {}
    for key, payload in tasks:
        futs[client.submit(fn, payload, pure=False)] = key
    try:
        for f in as_completed(list(futs), loop=client.loop):
            if f.status == "error":
                yield futs[f], None, error_text(f.exception())
            elif f.status == "cancelled":
                yield futs[f], None, "cancelled on the cluster"
            else:
                yield futs[f], f.result(), None
    finally:
        left = [f for f in futs if not f.done()]
        if left:
            client.cancel(left)


def run_tasks(fn, tasks, *, jobs: int | None = None, scheduler=None, connect_timeout: float = 5.0):
    """Run ``fn(payload)`` for every ``(key, payload)``; yield ``(key, result, error_text_or_None)`` as they finish.

    >>> sorted(run_tasks(abs, [("a", -1), ("b", 2)], jobs=1))
    [('a', 1, None), ('b', 2, None)]
    """
    tasks = list(tasks)
    if scheduler is not None:
        own = isinstance(scheduler, str)
        client = connect(scheduler, connect_timeout) if own else scheduler
        try:
            yield from _dask(fn, tasks, client)
        finally:
            if own:
                client.close()
        return
    jobs = jobs or os.cpu_count() or 1
    if jobs == 1 or len(tasks) <= 1:
        yield from _serial(fn, tasks)
    else:
        yield from _pool(fn, tasks, min(jobs, len(tasks)))

