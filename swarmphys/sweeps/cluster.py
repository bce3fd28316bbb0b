"""Where the runs of a sweep execute: a Dask LocalCluster, or an existing Dask cluster.

Both give a `dask.distributed.Client`; the sweep submits to it the same way, so a laptop and a
cluster run the same code path. A LocalCluster has one single-threaded worker process per core
(a run is CPU-bound Python: threads would share one interpreter lock).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from distributed import Client

__all__ = ["ClusterError", "connect", "default_workers", "total_threads"]


class ClusterError(RuntimeError):
    """The scheduler given cannot be reached (reported as one line)."""


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def connect(scheduler: str | None = None, workers: int | None = None) -> Iterator[tuple[Client, str]]:
    """A client on `scheduler` (an address such as tcp://host:8786), or on a new LocalCluster of
    `workers` single-threaded processes; yields (client, a description for the user).

    How long to try an unreachable scheduler is Dask's `distributed.comm.timeouts.connect`."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler)
        except (OSError, TimeoutError) as exc:
            raise ClusterError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        with client:
            yield client, f"scheduler {scheduler}"
        return
    n = workers or default_workers()
    with (
        LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,  # no dashboard; its HTTP endpoints on a free loopback port, not
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},  # 8787 (shared machines)
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client, f"a LocalCluster of {n} worker process{'es' if n > 1 else ''}"


def total_threads(client: Client) -> int:
    """Threads (task slots) of the cluster's workers right now."""
    return max(1, sum(client.nthreads().values()))
