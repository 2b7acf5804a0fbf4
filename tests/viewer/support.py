"""The run the viewer tests look at, and the view command in a subprocess."""

import subprocess
import sys

PARAMS = dict(W=128, H0=60, D=6, seed=0)
ARGS = ["--W", "128", "--H0", "60", "--D", "6", "--seed", "0"]


def start_view(args, env=None):
    """``tetrisdrag view ARGS`` in a subprocess; returns it and the URL it printed."""
    proc = subprocess.Popen([sys.executable, "-m", "tetrisdrag.cli", "view", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    line = proc.stdout.readline()
    if "http://" not in line:
        proc.kill()
        raise AssertionError(f"view printed no URL: {line!r} {proc.stderr.read()!r}")
    return proc, line.split(" at ")[1].split()[0]
