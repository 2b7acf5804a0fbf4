"""docs/_ext/registered_figure: a docs figure's caption is its registered one, for the
config of the analysis that drew it."""

import json
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
sys.path.insert(0, str(DOCS / "_ext"))
from registered_figure import caption_of  # noqa: E402


def test_the_caption_states_the_config_beside_the_picture(tmp_path):
    (tmp_path / "config.json").write_text(json.dumps({"level": 0.9, "interval": "BCa"}))
    caption = caption_of(tmp_path / "study_angle.png")
    assert "error bars of the work and the force: 90 % BCa bootstrap over runs" in caption
    assert "the exponent's: 90 % percentile bootstrap over runs" in caption


def test_an_unknown_figure_or_a_missing_config_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="no config.json"):
        caption_of(tmp_path / "study_angle.png")
    (tmp_path / "config.json").write_text("{}")
    with pytest.raises(ValueError, match="no registered figure 'nonesuch'"):
        caption_of(tmp_path / "nonesuch.png")


def test_every_docs_picture_of_the_quick_preset_has_its_caption():
    """Each picture in docs/quick is a registered figure, with the quick run's config beside it
    (the default level and interval kind)."""
    pictures = sorted((DOCS / "quick").glob("*.png"))
    assert pictures
    for picture in pictures:
        caption = caption_of(picture)
        assert "95 % percentile bootstrap" in caption or "no intervals" in caption, caption
