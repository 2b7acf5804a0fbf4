"""The live viewer's session without a browser: what it sends for a view."""

import numpy as np
from bokeh.document import Document
from bokeh.events import RangesUpdate

from tetrisdrag.model import Params
from tetrisdrag.plot import frames as fr
from tetrisdrag.plot.snapshot import _LIFTED, _OBJECT
from tetrisdrag.replay import Replay, Run
from tetrisdrag.viewer.server import PAN_MARGIN, Session


def test_downsample_keeps_what_a_person_looks_for():
    image = np.ones((8, 8), np.uint8)
    image[5, 6] = _LIFTED
    image[0, 1] = _OBJECT
    small = fr.downsample(image, 4)
    assert small.shape == (2, 2)
    assert small[1, 1] == _LIFTED and small[0, 0] == _OBJECT and small[0, 1] == 1
    assert fr.downsample(image, 1) is image


def test_a_zoomed_out_view_of_a_wide_bed_sends_a_small_image():
    replay = Replay(Params(W=2048, H0=60, D=4, seed=3, steps=4))
    session = Session(Document(), Run(replay, None, "test"), "lifted")
    bed = session.bed
    # The view and a margin each side (for panning), not all 2048 columns.
    assert session.image.data["image"][0].shape[1] <= (1 + 2 * PAN_MARGIN) * bed.frame_width + 1
    x0, x1, y0, y1 = session.window
    session._on_ranges(RangesUpdate(bed, x0=x0 - 0.5, x1=x1 - 0.5, y0=y0 - 1, y1=y1))
    data = session.image.data
    step = data["dw"][0] // data["image"][0].shape[1]
    assert step > 1 and data["image"][0].shape[1] <= 2 * bed.frame_width
    # Zoomed out, the lifted cluster still shows: every lifted dimer's block is lifted-green.
    assert (data["image"][0] == _LIFTED).any()
    assert (data["image"][0] == _OBJECT).any()
