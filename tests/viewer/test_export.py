"""The exported page's size limit."""

import pytest

from tetrisdrag.replay import Run
from tetrisdrag.viewer import export


def test_too_large_names_a_stride_that_fits(replay, tmp_path, monkeypatch):
    monkeypatch.setattr(export, "MAX_BYTES", export._PAGE_BYTES + 200_000)
    run = Run(replay, None, "test")
    with pytest.raises(export.ExportTooLarge, match="--stride") as e:
        export.export_html(run, tmp_path / "v.html", crop="full")
    stride = int(str(e.value).split("--stride ")[1].split()[0])
    out = export.export_html(run, tmp_path / "v.html", crop="full", stride=stride)
    assert out["frames"] == len(export.export_steps(replay.n_steps, stride))
    assert out["bytes"] <= export.MAX_BYTES
