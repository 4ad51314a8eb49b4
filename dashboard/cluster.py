"""Studies on a Dask cluster: a client for ``--workers N`` or ``--scheduler ADDRESS``, and the dashboard's
``VBI_SCHEDULER``. Dask is imported here only, when a cluster is asked for; core takes the client as it is.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import threading

CONNECT_SECONDS = 10  # how long to try a scheduler before saying it cannot be reached
SCHEDULER_VARIABLE = "VBI_SCHEDULER"


class SchedulerUnreachable(ValueError):
    """The Dask scheduler named could not be reached (a bad input: the command exits 2)."""


def _distributed():
    try:
        import distributed
    except ImportError:  # pragma: no cover - a dependency of the package
        raise ValueError("Dask is not installed: pip install 'dask[distributed]'") from None
    return distributed


def connect(address: str, timeout: float = CONNECT_SECONDS):
    """A ``distributed.Client`` of the scheduler at ``address`` (tcp://host:8786), or SchedulerUnreachable."""
    distributed = _distributed()
    _reachable(address, timeout)
    try:
        client = distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise SchedulerUnreachable(f"cannot reach the Dask scheduler at {address} ({reason[:160]})") from None
    return _prepared(client)


def _prepared(client):
    """``client``, with every worker of its cluster (and every one that joins) set up to solve at full speed."""
    from .dask_plugins import AllocatorSettings

    client.register_plugin(AllocatorSettings())
    return client


def _reachable(address: str, timeout: float) -> None:
    """Refuse at once a TCP address where nothing listens (Dask itself retries until its timeout)."""
    scheme, _, place = str(address).rpartition("://")
    if scheme not in ("", "tcp"):
        return  # tls:// and others: Dask's own connect says what is wrong
    host, _, port = place.rpartition(":")
    try:
        port_number = int(port)
    except ValueError:
        raise SchedulerUnreachable(f"the scheduler address {address!r} is not tcp://HOST:PORT") from None
    try:
        socket.create_connection((host.strip("[]") or "127.0.0.1", port_number), timeout=timeout).close()
    except OSError as error:
        reason = error.strerror or type(error).__name__
        raise SchedulerUnreachable(f"cannot reach the Dask scheduler at {address} ({reason})") from None


@contextlib.contextmanager
def study_client(workers: int | None = None, scheduler: str | None = None):
    """A Dask client for a study, closed on leaving: a LocalCluster of ``workers`` processes on this
    machine, the running scheduler at ``scheduler``, or None (solve in-process) when neither is given."""
    if workers is not None and scheduler is not None:
        raise ValueError("--workers starts a cluster here and --scheduler uses one elsewhere: give one of them")
    if workers is None and scheduler is None:
        yield None
        return
    if scheduler is not None:
        client = connect(scheduler)
        try:
            yield client
        finally:
            client.close()
        return
    distributed = _distributed()
    cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)  # fmt: skip
    client = _prepared(distributed.Client(cluster, set_as_default=False))
    try:
        yield client
    finally:
        client.close()
        cluster.close()


class SharedScheduler:
    """The dashboard's Dask client, when ``VBI_SCHEDULER`` names a scheduler: one per server process, made
    on first use and shared by its sessions' studies. ``describe()`` says on the page where studies run."""

    def __init__(self, address: str | None = None):
        self.address = address if address is not None else os.environ.get(SCHEDULER_VARIABLE) or None
        self._client = None
        self._problem = ""
        self._lock = threading.Lock()

    def client(self):
        """The client, or None (studies then use the server's own workers); a failure is said, not raised."""
        if self.address is None:
            return None
        with self._lock:
            if self._client is None or self._client.status in ("closed", "closing"):
                try:
                    self._client = connect(self.address)
                    self._problem = ""
                except SchedulerUnreachable as error:
                    self._client, self._problem = None, str(error)
            return self._client

    def describe(self) -> str:
        if self.address is None:
            return ""
        if self.client() is None:
            return f"The Dask cluster is unavailable ({self._problem}); studies run on this server's own workers."
        workers = len(self._client.scheduler_info().get("workers", {}))
        return f"Studies run on the Dask cluster at {self.address} ({workers} workers)."


_SHARED: SharedScheduler | None = None


def shared_scheduler() -> SharedScheduler:
    """This server process's :class:`SharedScheduler` (from ``VBI_SCHEDULER``)."""
    global _SHARED
    if _SHARED is None:
        _SHARED = SharedScheduler()
    return _SHARED
