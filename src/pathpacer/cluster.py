"""An existing Dask cluster as the executor of a batch (the optional extra ``cluster``: dask's distributed).

    client = connect("tcp://10.0.0.5:8786")           # the scheduler of `dask scheduler` / `dask worker ADDRESS`
    records = pp.plan_many(jobs, client)

The cluster does the scheduling: tasks of a worker that dies are rescheduled on the others, a task that
raises is tried again (``batch.TASK_RETRIES``).
"""

from __future__ import annotations

from .errors import InvalidInput, MissingDependency

INSTALL = "pip install 'pathpacer[cluster]'"
ADDRESS_VARIABLE = "DASK_SCHEDULER_ADDRESS"
CONNECT_TIMEOUT_S = 10.0


def connect(address: str, timeout_s: float = CONNECT_TIMEOUT_S, label: str = "--scheduler"):
    """A ``distributed.Client`` of the scheduler at ``address`` (``tcp://host:8786``)."""
    try:
        from distributed import Client
    except ImportError:
        raise MissingDependency(f"{label} {address}: planning on a Dask cluster needs dask's distributed package, "
                                f"which is not installed; install it with `{INSTALL}` (in a clone of pathpacer: "
                                f"`pip install -e '.[cluster]'`).") from None
    try:
        return Client(address, timeout=timeout_s)
    except (OSError, TimeoutError, ValueError) as err:
        raise InvalidInput(f"{label} {address}: no Dask scheduler answered there within {timeout_s:g} s "
                           f"({type(err).__name__}: {err}); start one with `dask scheduler` and its workers with "
                           f"`dask worker {address}`, or check the address (tcp://HOST:PORT, port 8786 by "
                           f"default).") from None


def describe(client) -> str:
    """``"the Dask scheduler at tcp://...: 2 workers, 2 threads"``."""
    threads = client.nthreads()
    return (f"the Dask scheduler at {client.scheduler.address}: {len(threads)} worker{'s' * (len(threads) != 1)}, "
            f"{sum(threads.values())} thread{'s' * (sum(threads.values()) != 1)}")
