"""The work against gravity of slanted drives, and the drives outside the model."""

import numpy as np
import pytest

from tetrisdrag.analysis.drives import pushes_sideways, rises, work_per_row
from tetrisdrag.model import InvalidParameters, Params
from tetrisdrag.simulation import Simulation


@pytest.mark.parametrize("drive, sideways", [((0, 1), False), ((1, 4), False), ((-1, 2), False),
                                             ((1, 1), False), ((2, 1), True), ((-3, 1), True)])
def test_pushes_sideways_is_the_drives_with_flat_pushes(drive, sideways):
    assert pushes_sideways(*drive) is sideways
    assert (0 in rises(*drive, 50)) is sideways


def test_rises_are_the_simulations_own():
    sim = Simulation(Params(W=64, H0=30, D=2, seed=1, drive=(1, 2), H=80))
    sim.run()
    yc = sim.records.yc
    np.testing.assert_array_equal(np.diff(yc), rises(1, 2, len(yc))[:-1])


def test_work_per_row_weighs_the_rising_steps():
    assert work_per_row([10, 99, 30], [1, 0, 1]) == 20.0
    assert work_per_row([10, 20], [2, 2]) == 15.0
    assert np.isnan(work_per_row([5], [0]))
    with pytest.raises(ValueError, match="steps"):
        work_per_row([1, 2], [1])


def test_a_bad_drive_is_refused():
    with pytest.raises(InvalidParameters):
        rises(1, 0, 3)
