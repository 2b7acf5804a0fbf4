"""The tracer section."""

import numpy as np

from tetrisdrag.analysis.sections.tracers import tracer_zones


def test_tracer_zones_scale_with_the_wedge():
    small = tracer_zones(3.0)     # a wedge narrower than 6 D: the zones of D
    assert small["near"] == (0.0, 2.0) and small["flank"] == (2.0, 6.0)
    assert small["far"] == (6.0, np.inf)
    wide = tracer_zones(18.0)     # a small object's wide wedge
    assert wide["near"] == (0.0, 6.0) and wide["flank"] == (6.0, 18.0)
    assert wide["far"] == (36.0, np.inf)
