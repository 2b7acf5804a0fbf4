"""TOML run configs: accepted forms, and one-line errors that name file, key and fix."""

import pytest

from tetrisdrag.config import KEYS, ConfigError, load_config, merge
from tetrisdrag.model import Params


def write(tmp_path, text, name="run.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


FULL = """
W = 64
H = 120
H0 = 40
D = 4
seed = 7
p_right = 1
max_sweeps = "none"
steps = 50
shape = "plate"
drive = "-1:2"
engine = "reference"
check = true
output = "out/run.nc"
png = "run.png"
interface = true
tracers = 6
snapshot_every = 10
surface = true
wake = false
column = true
quiet = false
"""


def test_every_key(tmp_path):
    cfg = load_config(write(tmp_path, FULL))
    assert set(cfg) == set(KEYS)
    assert cfg["max_sweeps"] is None and cfg["steps"] == 50
    assert cfg["p_right"] == 1.0 and isinstance(cfg["p_right"], float)
    assert cfg["tracers"] == (6, 6) and cfg["output"] == "out/run.nc"
    params = Params(**{k: cfg[k] for k in ("W", "H", "H0", "D", "seed", "p_right",
                                           "max_sweeps", "steps", "shape", "drive")})
    assert (params.W, params.H, params.max_sweeps) == (64, 120, None)
    assert (params.shape, params.drive) == ("plate", (-1, 2))


def test_run_table(tmp_path):
    path = write(tmp_path, 'W = 32\n[run]\nH0 = 20\nD = 2\ntracers = [4, 3]\n'
                           '[sweep]\nseed = [1, 2, 3]\n')
    assert load_config(path) == {"W": 32, "H0": 20, "D": 2, "tracers": (4, 3)}


def test_empty_file(tmp_path):
    assert load_config(write(tmp_path, "")) == {}


@pytest.mark.parametrize("text, key, close", [
    ("seeed = 1", "seeed", "seed"),
    ("h0 = 20", "h0", "H0"),
    ("[run]\nsnapshots_every = 3", "snapshots_every", "snapshot_every"),
])
def test_unknown_key_suggests_the_closest(tmp_path, text, key, close):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as e:
        load_config(path)
    msg = str(e.value)
    assert "\n" not in msg and str(path) in msg
    assert f"unknown key {key!r}" in msg and f"did you mean {close!r}" in msg
    assert "allowed keys: W, H, H0, D," in msg


def test_unknown_key_far_from_everything(tmp_path):
    with pytest.raises(ConfigError, match=r"unknown key 'zzzzzz'; allowed keys"):
        load_config(write(tmp_path, "zzzzzz = 1"))


def test_unknown_table(tmp_path):
    with pytest.raises(ConfigError, match=r"unknown table \[rnu\] \(did you mean 'run'\?\)"):
        load_config(write(tmp_path, "[rnu]\nW = 32"))


@pytest.mark.parametrize("text, key, want", [
    ('W = "64"', "W", "an integer"),
    ("W = 64.0", "W", "an integer"),
    ("seed = true", "seed", "an integer"),
    ('p_right = "half"', "p_right", "a number"),
    ('max_sweeps = "None"', "max_sweeps", 'an integer or "none"'),
    ("steps = 2.5", "steps", 'an integer or "none"'),
    ('engine = "numba"', "engine", '"fast" or "reference"'),
    ("check = 1", "check", "true or false"),
    ("output = 3", "output", "a path string"),
    ("tracers = [4, 0]", "tracers", "a positive integer or a list of two of them"),
    ("snapshot_every = 0", "snapshot_every", "a positive integer"),
    ('shape = "square"', "shape", '"diamond" or "disk" or "plate"'),
    ("drive = [1, 2]", "drive", 'a string "a:b"'),
    ("[run]\nquiet = \"yes\"", "quiet", "true or false"),
])
def test_wrong_type(tmp_path, text, key, want):
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as e:
        load_config(path)
    msg = str(e.value)
    assert "\n" not in msg and str(path) in msg
    assert f"key {key!r}" in msg and f"must be {want}" in msg and f"write e.g. {key} = " in msg


def test_key_in_both_places(tmp_path):
    with pytest.raises(ConfigError, match="'W' is set both at the top level and in"):
        load_config(write(tmp_path, "W = 32\n[run]\nW = 64\n"))


def test_run_must_be_a_table(tmp_path):
    with pytest.raises(ConfigError, match="'run' must be a table"):
        load_config(write(tmp_path, "run = 3"))


def test_bad_toml(tmp_path):
    path = write(tmp_path, "W = 32\nH0 = \n")
    with pytest.raises(ConfigError) as e:
        load_config(path)
    assert str(path) in str(e.value) and "not valid TOML" in str(e.value)
    assert "line 2" in str(e.value)


def test_not_utf8(tmp_path):
    path = tmp_path / "run.toml"
    path.write_bytes(b'output = "\xff"\n')
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(path)


def test_missing_and_unreadable(tmp_path):
    with pytest.raises(ConfigError,
                       match=r"nope.toml: cannot read the config file .*check the path"):
        load_config(tmp_path / "nope.toml")
    with pytest.raises(ConfigError, match="cannot read the config file"):
        load_config(tmp_path)  # a directory


def test_merge_explicit_values_win():
    config = {"W": 32, "H0": 20, "max_sweeps": 3, "steps": None, "quiet": True}
    overrides = {"W": 64, "H0": None, "max_sweeps": "none", "steps": 5, "quiet": False}
    assert merge(config, overrides) == {"W": 64, "H0": 20, "max_sweeps": None, "steps": 5,
                                        "quiet": False}
    assert config["W"] == 32 and overrides["max_sweeps"] == "none"
    assert merge({}, {"D": 2, "seed": None}) == {"D": 2}
