"""Hostile input, fuzzed: every subcommand's arguments and TOML files, from hypothesis.

Each example runs ``tetrisdrag`` in a forked child of this process (no fresh
imports, so hundreds of examples stay quick; a child that starts a pool or a
server is killed with its process group).  Whatever the input, the command
exits 0, 2 or 3, and on 2 or 3 says why in one line on stderr; never a
traceback.  A child still running after :data:`BUDGET_S` was given a valid
command that does real work (a large run): that is not a failure, and it is
counted, so that the test fails if most examples never reach an answer.
"""

import os
import signal
import sys
import tempfile
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tetrisdrag import cli
from tetrisdrag.cli import COMMANDS, build_parser

pytestmark = pytest.mark.slow

BUDGET_S = 6.0
#: What a user who means no harm may still type.
HOSTILE = ["0", "-1", "-0", "1e400", "nan", "inf", "-inf", str(2 ** 64), "9" * 40, "0x10",
           "1_000", "١٢", "Ⅻ", "ü", "", " ", "\t", "--", "-", "none", "None", "true",
           "../../../etc/passwd", "/dev/null", "/proc/self/mem", "/", ".", "~", "a" * 300,
           "0:1", "1:0", "-1:2", "2:0", "0:0", "3/0", "0/4", "4/4", "slurm", "1/2/3",
           "tcp://127.0.0.1:1", "diamond", "disk", "plate", "reference", "fast", "6x4",
           "0x0", "W=3", "'; rm -rf /", "$(reboot)", "\u202e", "\U0001F600", "nul\x7f"]
#: Small parameters that every command running a simulation starts from (the
#: fuzzed arguments come after them and may replace them).
SMALL = ["--W", "32", "--H0", "20", "--D", "2", "--steps", "3"]
BASE = {"run": SMALL + ["--no-png", "-q", "-o", "out.nc"], "trace": SMALL,
        "snapshot": SMALL + ["-o", "snap.png"], "animate": SMALL + ["-o", "a.gif"],
        "view": SMALL + ["--export", "page.html", "--no-browser"],
        "sweep": SMALL + ["--seeds", "0:2", "--workers", "1", "-o", "sweep-out", "-q"],
        "bench": ["--quick"], "reproduce": ["--quick", "-q"], "analyze": ["."],
        "figures": ["."]}


def flags(command: str) -> list[str]:
    """The option strings of a subcommand, from its parser."""
    top = build_parser(command)
    sub = next(a for a in top._actions if a.dest == "command").choices[command]
    return [a.option_strings[-1] for a in sub._actions
            if a.option_strings and a.option_strings[-1] != "--help"]


def tokens(command):
    value = st.one_of(st.sampled_from(HOSTILE), st.integers(-3, 64).map(str),
                      st.text(st.characters(blacklist_categories=("Cs",),
                                            blacklist_characters="\x00"), max_size=8))
    flag = st.sampled_from(flags(command))
    pair = st.tuples(flag, st.lists(value, max_size=2)).map(lambda t: [t[0], *t[1]])
    return st.lists(st.one_of(pair, value.map(lambda v: [v])), max_size=5).map(
        lambda groups: [t for g in groups for t in g])


def run_forked(argv, cwd) -> tuple:
    """``tetrisdrag argv`` in a forked child: (exit status or None if still running, stderr)."""
    err = tempfile.TemporaryFile()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        try:
            os.setsid()
            os.chdir(cwd)
            os.dup2(err.fileno(), 2)
            os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
            sys.stderr = os.fdopen(2, "w", buffering=1)
            sys.stdout = open(os.devnull, "w")
            rc = cli.main(argv)
        except SystemExit as e:
            rc = e.code if isinstance(e.code, int) else 2
        except BaseException:
            import traceback
            traceback.print_exc()
            rc = 99
        finally:
            sys.stderr.flush()
        os._exit(rc if isinstance(rc, int) else 98)
    t0 = time.monotonic()
    while time.monotonic() - t0 < BUDGET_S:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            err.seek(0)
            return os.waitstatus_to_exitcode(status), err.read().decode(errors="replace")
        time.sleep(0.01)
    os.killpg(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    return None, ""


class Outcomes:
    def __init__(self):
        self.answered = self.running = 0


def check(argv, cwd, outcomes):
    rc, err = run_forked(argv, cwd)
    if rc is None:
        outcomes.running += 1
        return
    outcomes.answered += 1
    assert "Traceback" not in err, (argv, err)
    assert rc in (0, 2, 3), (argv, rc, err)
    if rc:
        said = [line for line in err.splitlines()
                if line.strip() and not line.startswith("tetrisdrag: warning:")]
        assert len(said) == 1, (argv, err)


FUZZ = settings(max_examples=15, deadline=None, derandomize=True, database=None,
                suppress_health_check=list(HealthCheck))


@pytest.mark.parametrize("command", COMMANDS)
def test_fuzzed_arguments(command, tmp_path):
    outcomes = Outcomes()

    @FUZZ
    @given(tokens(command))
    def fuzz(extra):
        check([command, *BASE[command], *extra], tmp_path, outcomes)

    fuzz()
    assert outcomes.answered >= outcomes.running, vars(outcomes)


KEYS = ["W", "H", "H0", "D", "p_right", "seed", "seeds", "max_sweeps", "steps", "shape",
        "drive", "engine", "check", "interface", "tracers", "snapshot_every", "surface",
        "wake", "output", "nonsense", "Ω"]


def toml_value():
    scalar = st.one_of(
        st.integers(-2 ** 70, 2 ** 70).map(str), st.sampled_from(["32", "20", "2", "3"]),
        st.floats(allow_nan=True, allow_infinity=True).map(
            lambda f: {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(f), repr(f))),
        st.booleans().map(lambda b: "true" if b else "false"),
        st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=10).map(
            lambda s: '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'),
        st.sampled_from(['"none"', '"0:2"', '"disk"', '"0:1"', "1979-05-27", "{ a = 1 }"]))
    return st.one_of(scalar, st.lists(scalar, max_size=3).map(lambda v: f"[{', '.join(v)}]"))


def toml_doc():
    line = st.tuples(st.sampled_from(KEYS), toml_value()).map(lambda kv: f"{kv[0]} = {kv[1]}")
    table = st.sampled_from(["[sweep]", "[run]", "[params]", "[Ω]", ""])
    return st.one_of(
        st.tuples(table, st.lists(line, max_size=6)).map(lambda t: "\n".join([t[0], *t[1]])),
        st.text(max_size=60))


@pytest.mark.parametrize("command", ["run", "sweep"])
def test_fuzzed_toml_files(command, tmp_path):
    outcomes = Outcomes()

    @FUZZ
    @given(toml_doc())
    def fuzz(text):
        config = tmp_path / "config.toml"
        config.write_text(text, errors="surrogateescape")
        base = {"run": ["--no-png", "-q", "-o", "out.nc", "--steps", "3"],
                "sweep": ["-o", "sweep-out", "--workers", "1", "-q", "--steps", "3"]}[command]
        check([command, "--config", str(config), *base], tmp_path, outcomes)

    fuzz()
    assert outcomes.answered >= outcomes.running, vars(outcomes)
