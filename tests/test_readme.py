"""The README: short, its Python example runs, its links point at files that exist."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def _python_block() -> str:
    return README.split("```python\n", 1)[1].split("```", 1)[0]


def test_it_stays_short():
    assert len(README.splitlines()) <= 250


def test_the_python_example_runs_and_prints_the_run():
    code = _python_block()
    assert len(code.strip().splitlines()) <= 5
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert re.fullmatch(r"\d+ steps; F = \d+ at z = \d+\.\d\n", out), out


def test_the_links_name_files_of_the_repository():
    links = re.findall(r"\]\(([^)#]+)\)", README)
    assert links
    missing = [link for link in links if not (ROOT / link).exists()]
    assert not missing


def test_the_test_command_is_the_one_ci_runs():
    command = ("python3 -m venv .venv && . .venv/bin/activate && pip install -e '.[test]' "
               "&& python -m pytest")
    assert command in README
    assert command in (ROOT / ".ci" / "run").read_text()
