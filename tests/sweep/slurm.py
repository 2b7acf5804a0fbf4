"""A one-node SLURM on localhost (Debian's slurm-wlm and munge), for the tests and CI.

Everything lives in one directory: the munge key and socket, ``slurm.conf``,
the state, spool and log files.  Nothing is read from or written to
``/etc``: the clients find the cluster through ``SLURM_CONF``.

As a script::

    python tests/sweep/slurm.py start DIR   # prints: export SLURM_CONF=DIR/slurm.conf
    python tests/sweep/slurm.py stop DIR

As a library (the ``slurm`` fixture of ``conftest.py``)::

    cluster = LocalSlurm(tmp_dir).start()
    env = cluster.env          # os.environ with SLURM_CONF set
    cluster.stop()
"""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

#: Cores the node declares (config_overrides: more than the machine has is allowed,
#: so that a 4-task array runs at once on a 2-core machine).
CPUS = 4
DAEMONS = ("munged", "slurmctld", "slurmd")

CONF = """\
ClusterName=tetrisdrag
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
AuthType=auth/munge
AuthInfo=socket={root}/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={root}/state
SlurmdSpoolDir={root}/spool
SlurmctldPidFile={root}/slurmctld.pid
SlurmdPidFile={root}/slurmd.pid
SlurmctldLogFile={root}/slurmctld.log
SlurmdLogFile={root}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
KillWait=5
MinJobAge=600
SchedulerParameters=sched_interval=1
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=4096 State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


def available() -> bool:
    """Whether the daemons and clients are installed."""
    return all(shutil.which(x) for x in DAEMONS + ("sbatch", "squeue", "scancel", "sinfo"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LocalSlurm:
    """munged, slurmctld and slurmd for one node, all under ``root``."""

    def __init__(self, root):
        self.root = Path(root).resolve()
        self.conf = self.root / "slurm.conf"
        self.env = {**os.environ, "SLURM_CONF": str(self.conf)}

    def start(self, timeout=60.0) -> "LocalSlurm":
        """Write the configuration, start the three daemons, wait until the node is idle."""
        for sub in ("state", "spool"):
            (self.root / sub).mkdir(parents=True, exist_ok=True)
        key = self.root / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        self.conf.write_text(CONF.format(host=socket.gethostname().split(".")[0],
                                         root=self.root, cpus=CPUS, ctld_port=_free_port(),
                                         slurmd_port=_free_port()))
        r = self.root
        self._spawn("munged", ["munged", "-F", "-f", f"--key-file={key}",
                               f"--socket={r}/munge.socket", f"--pid-file={r}/munged.pid",
                               f"--log-file={r}/munged.log", f"--seed-file={r}/munged.seed"])
        self._wait(lambda: (r / "munge.socket").exists(), timeout, "munged's socket")
        self._spawn("slurmctld", ["slurmctld", "-D", "-i", "-f", str(self.conf)])
        self._spawn("slurmd", ["slurmd", "-D", "-f", str(self.conf),
                               "-N", socket.gethostname().split(".")[0]])
        self._wait(self._idle, timeout, "the node to be idle")
        return self

    def _spawn(self, name, argv):
        log = open(self.root / f"{name}.out", "w")
        proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=self.env,
                                start_new_session=True)
        (self.root / f"{name}.spawned").write_text(str(proc.pid))

    def _idle(self) -> bool:
        out = subprocess.run(["sinfo", "-h", "-o", "%t"], env=self.env, capture_output=True,
                             text=True)
        return out.returncode == 0 and out.stdout.strip() in ("idle", "mix")

    def _wait(self, ready, timeout, what):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if ready():
                return
            for name in DAEMONS:
                self._check_alive(name)
            time.sleep(0.2)
        raise RuntimeError(f"SLURM harness: no {what} after {timeout} s; see {self.root}/*.log")

    def _check_alive(self, name):
        spawned = self.root / f"{name}.spawned"
        if spawned.exists():
            pid = int(spawned.read_text())
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                log = (self.root / f"{name}.out").read_text()[-2000:]
                raise RuntimeError(f"SLURM harness: {name} exited: {log}") from None

    def run(self, *argv, check=True) -> str:
        """A SLURM client command against this cluster; its stdout."""
        out = subprocess.run(list(argv), env=self.env, capture_output=True, text=True)
        if check and out.returncode:
            raise RuntimeError(f"{' '.join(argv)}: {out.stderr.strip()}")
        return out.stdout

    def stop(self):
        """Stop the daemons this harness started (by their process ids)."""
        for name in reversed(DAEMONS):
            spawned = self.root / f"{name}.spawned"
            if not spawned.exists():
                continue
            pid = int(spawned.read_text())
            try:
                os.killpg(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            _wait_gone(pid)
            spawned.unlink()


def _wait_gone(pid, timeout=15.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        try:
            os.kill(pid, 0)
            os.waitpid(pid, os.WNOHANG)
        except (ProcessLookupError, ChildProcessError):
            return
        time.sleep(0.1)
    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def main(argv):
    if len(argv) != 2 or argv[0] not in ("start", "stop"):
        print("usage: slurm.py start|stop DIR", file=sys.stderr)
        return 2
    cluster = LocalSlurm(argv[1])
    if argv[0] == "start":
        cluster.start()
        print(f"export SLURM_CONF={cluster.conf}")
    else:
        cluster.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
