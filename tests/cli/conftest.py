"""Fixtures of the command-line tests: the command in-process, a small bed, trace parsing."""

import json

import pytest

from tetrisdrag.cli import main


@pytest.fixture
def cli(capsys):
    """``cli(*argv)`` runs ``tetrisdrag argv`` in-process: ``(status, stdout, stderr)``."""
    def run(*argv):
        rc = main(list(argv))
        out, err = capsys.readouterr()
        return rc, out, err
    return run


@pytest.fixture
def small():
    """The parameters of a small, quick run."""
    return ["--W", "64", "--H0", "40", "--D", "4", "--seed", "3"]


@pytest.fixture
def trace_lines():
    """``trace_lines(text)``: the JSON objects of a trace's lines."""
    return lambda text: [json.loads(line) for line in text.splitlines() if line.strip()]
