"""analysis.study: every registered figure's caption states what its intervals are."""

import re

import pytest

from tetrisdrag.analysis.config import AnalysisConfig
from tetrisdrag.analysis.registry import figures
from tetrisdrag.analysis.stats import interval_phrase
from tetrisdrag.analysis.study import CONFIG_METHOD, Figure, Intervals

#: Not the default config: another level and the other interval kind.
OTHER = AnalysisConfig(level=0.9, band_level=0.5, interval="BCa")

FIGURES = [pytest.param(f, id=f.stem) for _, f in figures()]


def _expected(item, cfg):
    """The phrase a caption must hold for one declared item under ``cfg``."""
    if isinstance(item, str):
        return item
    method = cfg.interval if item.method == CONFIG_METHOD else item.method
    return interval_phrase(getattr(cfg, item.level), method, item.over, item.what)


@pytest.mark.parametrize("fig", FIGURES)
def test_every_caption_states_its_intervals_under_the_config(fig):
    assert fig.intervals, f"{fig.stem} declares no intervals (nor that it draws none)"
    items = (fig.intervals,) if isinstance(fig.intervals, str) else fig.intervals
    for cfg in (OTHER, AnalysisConfig()):
        caption = fig.caption_for(cfg)
        for item in items:
            assert _expected(item, cfg) in caption, (fig.stem, caption)
    # the level is the config's, never a number written into the caption
    assert not re.search(r"\d\s?%", fig.caption), fig.caption
    assert "95 %" not in fig.caption_for(OTHER) and "68 %" not in fig.caption_for(OTHER)


def test_the_other_interval_kind_reaches_the_captions_that_follow_the_config():
    following = [f for _, f in figures() if not isinstance(f.intervals, str)
                 and any(isinstance(i, Intervals) and i.method == CONFIG_METHOD
                         for i in f.intervals)]
    assert following
    for f in following:
        assert "90 % BCa bootstrap over runs" in f.caption_for(OTHER)
        assert "95 % percentile bootstrap over runs" in f.caption_for()


def test_a_level_in_the_caption_is_the_configs():
    fig = Figure("acf", "grey: the {level} white-noise band", "m:f", intervals="no bootstrap")
    assert fig.caption_for(OTHER) == "grey: the 90 % white-noise band; no bootstrap."
    assert fig.caption_for() == "grey: the 95 % white-noise band; no bootstrap."


def test_several_intervals_and_words_in_their_order():
    fig = Figure("f", "F", "m:f", intervals=("bands: +-1 SE", Intervals("bars", over="seeds"),
                                              Intervals("legend", level="band_level",
                                                        method="percentile")))
    assert fig.caption_for(OTHER) == ("F; bands: +-1 SE; bars: 90 % BCa bootstrap over seeds; "
                                      "legend: 50 % percentile bootstrap over runs.")


def test_a_figure_without_intervals_says_nothing_of_them():
    assert Figure("f", "F", "m:f").caption_for(OTHER) == "F"


@pytest.mark.parametrize("kw", [{"level": "n_boot"}, {"method": "studentized"}])
def test_intervals_name_a_config_level_and_a_known_method(kw):
    with pytest.raises(ValueError):
        Intervals(**kw)
