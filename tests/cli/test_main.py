"""What every subcommand shares: user errors in one line, exit statuses, the console script."""

import subprocess
import sys

import pytest


@pytest.mark.parametrize("argv, words", [
    (["run", "--W", "7"], "W must be an even integer"),
    (["run", "--W", "64", "--H0", "40", "--D", "4", "--H", "45"], "H must be >="),
    (["trace", "--W", "64"], "missing parameters"),
    (["run", "--p-right", "1.5"], "p_right"),
    (["run", "--config", "/nonexistent/run.toml"], "cannot read"),
    (["trace", "--resume", "/nonexistent.h5"], "checkpoint"),
    (["trace", "--W", "64", "--H0", "40", "--D", "4", "--checkpoint", "x.h5"],
     "--checkpoint-at"),
    (["run", "-o", "/nonexistent-dir/x.nc"], "does not exist"),
    (["trace", "--W", "64", "--H0", "40", "--D", "4", "--shape", "square"],
     "shape must be one of diamond, disk, plate"),
    (["trace", "--W", "64", "--H0", "40", "--D", "4", "--drive=1:0"], "drive 1:0 is not allowed"),
    (["run", "--drive", "up"], "--drive=1:2"),
    (["sweep", "--W", "64", "--H0", "40", "--D", "4", "--drive", "0:1", "--drive=1:0", "-o", "x"],
     "drive 1:0 is not allowed"),
])
def test_user_errors_one_line_exit_2(argv, words, cli):
    rc, out, err = cli(*argv)
    assert rc == 2
    assert out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_console_script_errors_have_no_traceback(tmp_path):
    bad = tmp_path / "corrupt.h5"
    bad.write_bytes(b"not an hdf5 file at all")
    for argv in (["trace", "--W", "7", "--H0", "8", "--D", "1"], ["trace", "--resume", str(bad)],
                 ["run", "--bogus"]):
        p = subprocess.run([sys.executable, "-m", "tetrisdrag.cli", *argv],
                           capture_output=True, text=True, cwd=tmp_path)
        assert p.returncode == 2, p.stderr
        assert "Traceback" not in p.stderr and p.stdout == ""
        assert len(p.stderr.strip().splitlines()) == 1


def test_verbosity_flags_set_the_library_log_level(cli, small, monkeypatch):
    """-v shows the library's DEBUG lines, -q hides INFO; every subcommand takes both."""
    import logging
    seen = {}
    real = __import__("tetrisdrag.cli", fromlist=["log_to_stderr"]).log_to_stderr

    def spy(args):
        handler = real(args)
        seen[args.command] = logging.getLogger("tetrisdrag").level
        return handler

    monkeypatch.setattr("tetrisdrag.cli.log_to_stderr", spy)
    for flag, level in (("-v", logging.DEBUG), ("-q", logging.WARNING), (None, logging.INFO)):
        argv = ["trace", *small, "--steps", "1"] + ([flag] if flag else [])
        assert cli(*argv)[0] == 0
        assert seen["trace"] == level, flag
    log = logging.getLogger("tetrisdrag")
    assert not log.handlers[1:] and log.level == logging.NOTSET, "main leaves the logger as it was"


def test_log_lines_name_the_command():
    import io
    import logging

    from tetrisdrag.cli import build_parser, log_to_stderr
    args = build_parser("trace").parse_args(["trace", "-v"])
    handler = log_to_stderr(args)
    try:
        handler.setStream(stream := io.StringIO())
        logging.getLogger("tetrisdrag.sweep").info("3 runs to run")
        logging.getLogger("tetrisdrag.sweep").warning("a damaged file")
    finally:
        logging.getLogger("tetrisdrag").removeHandler(handler)
    assert stream.getvalue().splitlines() == ["tetrisdrag trace: 3 runs to run",
                                              "tetrisdrag trace: warning: a damaged file"]
