"""The registry of recordable extras: one declaration drives every place that names them."""

import pytest

from tetrisdrag import config, observables, sweep
from tetrisdrag.cli import build_parser
from tetrisdrag.cli.options import SWEPT_KEYS
from tetrisdrag.model import Params
from tetrisdrag.runner import RunSpec, prepare

P = Params(W=32, H0=20, D=2, seed=1)
#: A value that turns each extra on, as the command line and a config file write it.
ON = {"interface": ("", True), "tracers": ("3x2", [3, 2]), "snapshot_every": ("4", 4),
      "surface": ("", True), "wake": ("", True), "column": ("", True)}


def test_the_examples_cover_every_extra():
    assert set(ON) == set(observables.options())


@pytest.mark.parametrize("key", sorted(ON))
def test_one_option_reaches_flags_configs_sweeps_and_runs(key, tmp_path):
    opt = observables.options()[key]
    text, toml_value = ON[key]
    argv = [opt.flag] + ([text] if text else [])
    for command in (["run"], ["sweep", "-o", str(tmp_path)]):
        args = build_parser().parse_args(command + argv)
        assert getattr(args, key) not in (None, False)
    assert key in config.KEYS and key in sweep.SWEEP_KEYS and key in sweep.RECORDING
    value = opt.normalise(toml_value)
    assert RunSpec(P).recording[key] in (None, False)
    sim = prepare(RunSpec(P, **{key: value}))
    assert [type(o) for o in sim.observers] == [observables.registry()[key]]


def test_recording_normalises_and_refuses():
    rec = observables.recording({"tracers": 3, "surface": 1})
    assert rec["tracers"] == (3, 3) and rec["surface"] is True and rec["interface"] is False
    with pytest.raises(ValueError, match="tracer"):
        observables.recording({"tracers": (0, 2)})
    with pytest.raises(ValueError, match="snapshot_every"):
        observables.recording({"snapshot_every": 0})
    with pytest.raises(ValueError, match="unknown recording option 'surfce'"):
        observables.recording({"surfce": True})


def test_runs_attach_in_registry_order():
    sim = prepare(RunSpec(P, wake=True, interface=True, snapshot_every=2))
    order = list(observables.registry().values())
    kinds = [type(o) for o in sim.observers]
    assert kinds == sorted(kinds, key=order.index) and len(kinds) == 3


def test_sweep_axes_are_the_swept_flags():
    assert SWEPT_KEYS == sweep.AXES
