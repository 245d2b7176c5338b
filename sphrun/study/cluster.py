"""The Dask cluster a study runs on: a local one by default, any running one by address.

* :func:`require` — the ``dist`` extra (dask.distributed; scipy for calibrate) or a user error (exit
  2) with the exact install command;
* :func:`connect` — a context manager giving a ``distributed.Client`` and one line describing the
  cluster: a ``LocalCluster`` of worker processes (one per core by default), **one Dask thread each**,
  scheduler, workers and dashboard listening on 127.0.0.1 only; or, with ``scheduler``, a client of
  that scheduler.

One Dask thread per worker process because Numba's threading layer takes no concurrent callers: two
runs in one process at the same time would share (and corrupt) its thread pool. The Numba threads of
each run are ``--threads-per-worker`` (default 1), set by the same ``--threads`` path ``sphrun run``
uses; a worker of a foreign cluster with several Dask threads still runs one variant at a time
(:data:`sphrun.study.sweep.RUN_LOCK`).
"""

from __future__ import annotations

import os
from contextlib import contextmanager

from ..errors import DeckError, SphrunError, Where

INSTALL = "pip install 'sphrun[dist]'"
INSTALL_CHECKOUT = "pip install -e '.[dist]'"
LOCAL_HOST = "127.0.0.1"
DASHBOARD = "127.0.0.1:8787"


def require(command: str, modules: tuple[str, ...] = ("distributed",)) -> None:
    """Import the optional modules a study needs, or raise the user error naming the install command."""
    import importlib

    for mod in modules:
        try:
            importlib.import_module(mod)
        except ImportError as exc:
            raise SphrunError(f"sphrun {command} needs the 'dist' extra ({mod} is not installed: {exc}); "
                              f"install it with: {INSTALL}   (in a sphrun checkout: {INSTALL_CHECKOUT})") from None


def local_workers(threads_per_worker: int) -> int:
    """One worker process per core, each running ``threads_per_worker`` Numba threads."""
    return max(1, (os.cpu_count() or 1) // max(1, threads_per_worker))


def _dashboard(link: str | None) -> str:
    import importlib.util

    if importlib.util.find_spec("bokeh") is None:
        return "no dashboard (bokeh is not installed)"
    return f"dashboard {link}" if link else "no dashboard"


@contextmanager
def connect(workers: int | None = None, scheduler: str | None = None, threads_per_worker: int = 1,
            dashboard_address: str = DASHBOARD):
    """Yield ``(client, description)``; a local cluster is closed (its processes ended) on exit."""
    from distributed import Client, LocalCluster

    if workers is not None and workers < 1:
        raise DeckError(f"--workers {workers}", Where("--workers"), expected="a positive number of worker processes")
    if threads_per_worker < 1:
        raise DeckError(f"--threads-per-worker {threads_per_worker}", Where("--threads-per-worker"),
                        expected="a positive number of Numba threads")
    if scheduler and workers is not None:
        raise DeckError("--workers and --scheduler exclude each other", Where("--workers"),
                        expected="--workers N (a local cluster) or --scheduler ADDRESS (a running one)")
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise DeckError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}", Where("--scheduler"),
                            expected="the address of a running 'dask scheduler', e.g. tcp://127.0.0.1:8786") from None
        try:
            yield client, _remote_description(client, scheduler, threads_per_worker)
        finally:
            client.close()
        return
    n = workers or local_workers(threads_per_worker)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host=LOCAL_HOST,
                           dashboard_address=dashboard_address, worker_dashboard_address=None)
    try:
        client = Client(cluster)
        try:
            desc = (f"local cluster: {n} worker process{'es' if n > 1 else ''} on {LOCAL_HOST}, 1 Dask thread and "
                    f"{threads_per_worker} Numba thread{'s' if threads_per_worker > 1 else ''} each (Numba's threading "
                    f"layer takes no concurrent callers); {_dashboard(client.dashboard_link)}")
            yield client, desc
        finally:
            client.close()
    finally:
        cluster.close()


def _remote_description(client, address: str, threads_per_worker: int) -> str:
    nthreads = client.nthreads()
    many = sum(1 for n in nthreads.values() if n > 1)
    desc = (f"scheduler {address}: {len(nthreads)} worker{'s' if len(nthreads) != 1 else ''} now, "
            f"{threads_per_worker} Numba thread{'s' if threads_per_worker > 1 else ''} per run; "
            f"{_dashboard(client.dashboard_link)}")
    if many:
        desc += (f"; {many} worker(s) have several Dask threads: each runs one variant at a time (Numba's threading "
                 "layer takes no concurrent callers), start workers with --nthreads 1")
    if not nthreads:
        desc += "; no worker is connected yet: tasks wait for one"
    return desc
