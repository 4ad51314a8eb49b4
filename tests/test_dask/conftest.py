"""Real Dask clusters for the tests: a `dask scheduler` and `dask worker` processes on 127.0.0.1."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
distributed = pytest.importorskip("distributed")


def pytest_collection_modifyitems(items):
    for item in items:
        if Path(item.fspath).is_relative_to(Path(__file__).parent):
            item.add_marker(pytest.mark.dask)


class Cluster:
    """A scheduler and workers in their own processes, stopped (and checked gone) on close."""

    def __init__(self, folder: Path, workers: int):
        self.file = folder / "scheduler.json"
        self.log = (folder / "cluster.log").open("w")
        quiet = {"stdout": self.log, "stderr": subprocess.STDOUT, "cwd": ROOT}
        self.scheduler = subprocess.Popen([sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1",
                                           "--port", "0", "--no-dashboard", "--scheduler-file", str(self.file)],
                                          **quiet)  # fmt: skip
        deadline = time.monotonic() + 60
        while not self.file.exists():
            self._check(deadline)
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written whole, but give the writer its moment
        self.address = json.loads(self.file.read_text())["address"]
        self.workers = [subprocess.Popen([sys.executable, "-m", "dask", "worker", self.address, "--nworkers", "1",
                                          "--nthreads", "1", "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                                          "--name", f"worker-{i}"], **quiet) for i in range(workers)]  # fmt: skip
        with distributed.Client(self.address, timeout=30) as client:
            while len(client.scheduler_info()["workers"]) < workers:
                self._check(deadline)
                time.sleep(0.2)

    def _check(self, deadline):
        if time.monotonic() > deadline or self.scheduler.poll() is not None:
            self.close()
            pytest.fail("the Dask cluster did not start")

    @property
    def processes(self):
        return [self.scheduler, *self.workers]

    def close(self):
        for group in (self.workers, [self.scheduler]):  # the workers first, so that none waits for the scheduler
            for process in group:
                if process.poll() is None:
                    process.terminate()
            for process in group:
                try:
                    process.wait(10)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait(5)
        self.log.close()


@pytest.fixture
def cluster(tmp_path):
    started = Cluster(tmp_path, workers=2)
    yield started
    started.close()
    assert all(process.poll() is not None for process in started.processes)  # the test leaves no processes


