"""The version from git, the commit and the dirty flag, in every file the package writes."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import pytest

import tetrisdrag
from tetrisdrag import _provenance
from tetrisdrag.analysis.results import AnalysisResults
from tetrisdrag.checkpoint import save_checkpoint
from tetrisdrag.io import write_results
from tetrisdrag.model import Params
from tetrisdrag.simulation import Simulation

REPO = Path(__file__).resolve().parents[1]
#: PEP 440 as setuptools-scm writes it: release, .devN before a tag, +g<commit>[.d<date>].
VERSION = re.compile(r"\d+(\.\d+)+(\.dev\d+)?(\+g(?P<commit>[0-9a-f]{7,})(\.d\d{8})?)?")


def git(*args) -> str:
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True,
                          check=True).stdout.strip()


needs_checkout = pytest.mark.skipif(
    not (REPO / ".git").exists() or shutil.which("git") is None,
    reason="not a git checkout")


def test_version_is_pep440_from_git():
    assert VERSION.fullmatch(tetrisdrag.__version__), tetrisdrag.__version__
    assert tetrisdrag.provenance()["tetrisdrag_version"] == tetrisdrag.__version__


@needs_checkout
def test_in_a_checkout_the_commit_and_dirty_flag_are_the_checkout_s():
    info = tetrisdrag.provenance()
    assert info["git_commit"] == git("rev-parse", "HEAD")
    assert info["git_dirty"] == bool(git("status", "--porcelain", "--untracked-files=no"))


def test_the_build_s_commit_and_dirty_flag_are_read_from_the_version(monkeypatch):
    monkeypatch.setattr(_provenance, "__version__", "0.1.dev7+gabc1234.d20260101")
    monkeypatch.setattr(_provenance, "_BUILD_COMMIT", "gabc1234")
    assert (_provenance._build_commit(), _provenance._build_dirty()) == ("abc1234", True)
    monkeypatch.setattr(_provenance, "__version__", "0.1.dev7+gabc1234")
    assert _provenance._build_dirty() is False
    monkeypatch.setattr(_provenance, "_BUILD_COMMIT", None)
    assert (_provenance._build_commit(), _provenance._build_dirty()) == (None, None)


def test_version_option_names_the_commit():
    out = subprocess.run([sys.executable, "-m", "tetrisdrag.cli", "--version"],
                         capture_output=True, text=True, check=True).stdout.strip()
    info = tetrisdrag.provenance()
    assert out.startswith(f"tetrisdrag {tetrisdrag.__version__} (git commit ")
    assert info["git_commit"] and info["git_commit"] in out


def test_import_runs_no_git_and_reads_no_metadata():
    """The version is fixed at build time: importing the package and the CLI loads
    neither the provenance module (which may run git) nor importlib.metadata."""
    probe = ("import sys, tetrisdrag, tetrisdrag.cli; tetrisdrag.__version__; "
             "print(sorted(m for m in ('tetrisdrag._provenance', 'importlib.metadata', "
             "'subprocess') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


@pytest.fixture(scope="module")
def sim():
    s = Simulation(Params(W=32, H0=12, D=2, seed=1))
    s.run()
    return s


def _expected_attrs():
    info = tetrisdrag.provenance()
    out = {"tetrisdrag_version": info["tetrisdrag_version"]}
    if info["git_commit"] is not None:
        out.update(git_commit=info["git_commit"], git_dirty=int(info["git_dirty"]))
    return out


def _attrs(f, names):
    """netCDF numbers read by h5py are 1-element arrays."""
    return {k: (f.attrs[k] if isinstance(f.attrs[k], str) else int(f.attrs[k].reshape(-1)[0]))
            for k in names if k in f.attrs}


def test_results_file_records_version_commit_and_dirty_flag(sim, tmp_path):
    path = write_results(tmp_path / "run.nc", sim, wall_time_s=0.1)
    want = _expected_attrs()
    with h5py.File(path) as f:
        assert _attrs(f, want) == want
        assert f.attrs["source"] == _provenance_source(want)


def _provenance_source(want):
    dirty = ", with uncommitted changes" if want.get("git_dirty") else ""
    return (f"tetrisdrag {want['tetrisdrag_version']} "
            f"(git commit {want.get('git_commit', 'not recorded')}{dirty})")


def test_checkpoint_records_version_commit_and_dirty_flag(tmp_path):
    s = Simulation(Params(W=32, H0=12, D=2, seed=1))
    s.settle()
    s.step()
    path = save_checkpoint(s, tmp_path / "run.ckpt.h5")
    want = _expected_attrs()
    with h5py.File(path) as f:
        assert {k: (v if isinstance(v, str) else int(v)) for k, v in f.attrs.items()
                if k in want} == want
    assert Simulation.from_checkpoint(path).k == 1


def test_analysis_json_records_provenance(tmp_path):
    res = AnalysisResults(ensemble=None, checks=None, sections={"force": None})
    path = res.to_json(tmp_path / "analysis.json")
    d = json.loads(path.read_text())
    assert d["provenance"] == tetrisdrag.provenance()
    back = AnalysisResults.from_dict(d)
    assert back.ensemble is None and back.sections == {"force": None}


def test_report_versions_name_the_commit():
    from tetrisdrag.reproduce import versions
    v = versions()
    assert {k: v[k] for k in tetrisdrag.provenance()} == tetrisdrag.provenance()


def test_report_versions_name_tetrisdrag_once():
    """The report names the version of the code imported, never the metadata an editable
    install wrote when it was installed beside it."""
    from tetrisdrag.reproduce import versions
    v = versions()
    assert [k for k in v if k.startswith("tetrisdrag")] == ["tetrisdrag_version"]
    assert v["tetrisdrag_version"] == tetrisdrag.__version__
