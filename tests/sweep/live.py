"""A live Dask cluster for the tests: a scheduler and workers, each its own process."""

import socket
import subprocess
import sys
from pathlib import Path

from dask import distributed


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LiveCluster:
    """``dask scheduler`` and ``dask worker`` processes (no nanny: a killed worker stays dead)."""

    def __init__(self, n_workers=2):
        self.address = f"tcp://127.0.0.1:{free_port()}"
        bindir = Path(sys.executable).parent
        self.scheduler = subprocess.Popen(
            [bindir / "dask", "scheduler", "--host", "127.0.0.1", "--port",
             self.address.rsplit(":", 1)[1], "--no-dashboard"], stderr=subprocess.DEVNULL)
        self.workers = [subprocess.Popen(
            [bindir / "dask", "worker", self.address, "--nthreads", "1", "--no-nanny",
             "--no-dashboard", "--host", "127.0.0.1"], stderr=subprocess.DEVNULL)
            for _ in range(n_workers)]
        with distributed.Client(self.address, timeout=120) as client:
            client.wait_for_workers(n_workers, timeout=300)

    def close(self):
        """Stop every process still running (SIGTERM, then SIGKILL after a minute)."""
        for proc in self.workers + [self.scheduler]:
            if proc.poll() is None:
                proc.terminate()
        for proc in self.workers + [self.scheduler]:
            try:
                proc.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
