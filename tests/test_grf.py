"""The GRF conventions: the peak finder counts what scipy.signal.find_peaks counts."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks

from predyn.grf import force_peaks


def test_force_peaks_are_scipy_s_peaks_of_the_zero_padded_curve() -> None:
    rng = np.random.default_rng(7)
    for trial in range(600):
        y = rng.normal(size=int(rng.integers(1, 50)))
        if trial % 3 == 0:
            y = np.round(y, 1)  # flat tops and flat valleys
        if trial % 4 == 0:
            y = np.cumsum(y)
        prominence = float(rng.choice([0.0, 0.05, 0.3, 1.0]))
        expected, _ = find_peaks(np.concatenate([[0.0], y, [0.0]]), prominence=prominence)
        np.testing.assert_array_equal(force_peaks(y, prominence), expected - 1)


@pytest.mark.parametrize(("y", "prominence", "peaks"), [
    ([0.2, 1.1, 0.7, 1.2, 0.1], 0.1, [1, 3]),      # two humps of a walking vGRF
    ([0.2, 1.1, 1.05, 1.2, 0.1], 0.1, [3]),        # a dip too shallow for a second peak
    ([1.0, 0.5, 0.2], 0.1, [0]),                   # a curve that starts high (stance cut)
    ([0.3, 0.9, 0.9, 0.9, 0.2], 0.1, [2]),         # a flat top counts once, at its middle
])
def test_force_peaks_of_known_curves(y: list[float], prominence: float,
                                     peaks: list[int]) -> None:
    assert force_peaks(np.asarray(y), prominence).tolist() == peaks
