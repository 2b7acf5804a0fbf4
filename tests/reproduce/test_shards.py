"""reproduce in shards: the tasks of a job array fill one preset's runs, as one process does."""

import numpy as np
import pytest

from tetrisdrag import reproduce as rp
from tetrisdrag.analysis.designs import study_sweep
from tetrisdrag.analysis.study import Study
from tetrisdrag.cli import main
from tetrisdrag.io import read_results
from tetrisdrag.sweep import Shard


@pytest.fixture
def preset():
    two = Study("two", "two sweeps", None, design=lambda W: [study_sweep("small", 32, 20, 2, 3),
                                                            study_sweep("big", 48, 30, 2, 2)])
    return rp.Preset("two", W=64, sizing={"two": {}}, analysed=False, studies=(two,))


def _runs(out):
    return {p.relative_to(out).as_posix(): read_results(p).F.values
            for p in sorted((out / "runs").glob("*/W*.nc"))}


def test_shards_fill_the_preset_as_one_process_does(preset, tmp_path):
    one = tmp_path / "one"
    rp.reproduce(one, preset, workers=1, progress=False)
    shared = tmp_path / "shared"
    for i in (1, 0):
        path = rp.reproduce(shared, preset, workers=1, progress=False, shard=Shard(i, 2))
        assert path.name == "status.md"
    assert "5 of 5 runs done" in path.read_text()
    a, b = _runs(one), _runs(shared)
    assert sorted(a) == sorted(b) and len(a) == 5
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])
    ledger = (shared / "runs" / "timings.json").read_text()
    assert '"small"' in ledger and '"big"' in ledger


def test_a_bad_shard_is_one_line(tmp_path, capsys):
    assert main(["reproduce", "--preset", "tiny", "-o", str(tmp_path / "r"), "--shard",
                 "3/2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "shard" in err


@pytest.mark.parametrize("command", [["reproduce", "--preset", "tiny", "-q"],
                                     ["sweep", "--W", "32", "--H0", "20", "--D", "2",
                                      "--seeds", "0:1", "-q"]])
@pytest.mark.parametrize("address", ["ü", "a b", "1/2/3"])
def test_a_scheduler_address_that_is_none_is_one_line(command, address, tmp_path, capsys):
    assert main(command + ["-o", str(tmp_path / "r"), "--scheduler", address]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "not an address" in err


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "head:8786", "tls://[::1]:8786",
                                     "node-07.cluster.local", "ws://10.0.0.2:8786"])
def test_an_address_of_every_form_dask_takes_passes_the_check(address):
    from tetrisdrag.cli.sweep import _check_address
    _check_address(address)
