"""status: a preset's sweeps read from their files: done, in flight, pending, CPU time left."""

import pytest

from tetrisdrag import reproduce as rp
from tetrisdrag.analysis.designs import study_sweep
from tetrisdrag.analysis.study import Study
from tetrisdrag import status as st
from tetrisdrag.runner import RunSpec, SaveCheckpoint, drive, prepare
from tetrisdrag.sweep import Sweep, checkpoint_path


@pytest.fixture
def preset():
    two = Study("two", "two sweeps", None, design=lambda W: [study_sweep("small", 32, 20, 2, 3),
                                                            study_sweep("big", 64, 40, 2, 2)])
    return rp.Preset("two", W=64, sizing={"two": {}}, analysed=False, studies=(two,))


def test_nothing_run_is_all_pending_at_the_prior(preset, tmp_path):
    rows = st.preset_status(preset, tmp_path)
    assert [(r.name, r.runs, r.done, r.in_flight, r.pending) for r in rows] == [
        ("small", 3, 0, 0, 3), ("big", 2, 0, 0, 2)]
    assert rows[1].cpu_left_s == pytest.approx(2 * st.PRIOR_S_PER_ROW3 * 40**3)
    assert "prior" in rows[0].basis


def test_done_runs_set_the_rate_and_a_checkpoint_counts_its_steps(preset, tmp_path):
    (_, base, grid, seeds, opts), (_, base2, grid2, _, _) = preset.sweeps()
    result = Sweep(base, grid, seeds, tmp_path / "small").run(workers=1, progress=False)
    cpu = result.index.cpu_time_s
    big = Sweep(base2, grid2, "0:2", tmp_path / "big")
    (spec, path), _ = big.specs()
    ckpt = checkpoint_path(path)
    ckpt.parent.mkdir(parents=True)
    sim = prepare(RunSpec(spec.params))
    drive(sim, [SaveCheckpoint(ckpt, 9)], until=9)
    small, big_row = st.preset_status(preset, tmp_path)
    assert (small.done, small.pending, small.cpu_left_s) == (3, 0, 0.0)
    assert small.cpu_done_s == pytest.approx(cpu.sum())
    assert (big_row.done, big_row.in_flight, big_row.pending) == (0, 1, 1)
    rate = cpu.mean() / 20**3
    assert big_row.cpu_left_s == pytest.approx(rate * 40**3 * (1 + (1 - 10 / 40) ** 3))
    text = st.render_status([small, big_row])
    assert "3 of 5 runs done, 1 in flight" in text and "| big | 64 | 40 | 2 | 2 | 0 | 1 | 1 |" \
        in text


def test_reproduce_of_an_unanalysed_preset_runs_the_sweeps_and_writes_the_status(preset,
                                                                                   tmp_path):
    path = rp.reproduce(tmp_path / "out", preset, workers=1, progress=False)
    assert path.name == "status.md"
    assert "5 of 5 runs done, 0 in flight" in path.read_text()


def test_the_scale_preset_is_its_designs():
    sweeps = {name: (base, grid, seeds, opts) for name, base, grid, seeds, opts
              in rp.PRESETS["scale"].sweeps()}
    assert sweeps["fss25-D128"] == ({"W": 4096, "H0": 3200}, {"D": [128]}, "0:24", {})
    assert sweeps["fss50-D2"] == ({"W": 128, "H0": 100}, {"D": [2]}, "0:40", {})
    assert sweeps["z0-D4-H0-6400"] == ({"W": 8192, "H0": 6400}, {"D": [4]}, "0:8",
                                       {"column": True})
    assert sweeps["z0-D8-H0-3200"][2] == "0:32"
    assert sweeps["width2x-fss50-D64"][0] == {"W": 8192, "H0": 3200}
    assert len(sweeps) == 6 + 6 + 12 + 1 + 3
    for base, grid, _, _ in sweeps.values():
        W, H0, D = base["W"], base["H0"], grid["D"][0]
        assert W & (W - 1) == 0 and W >= H0 + 4 * D
