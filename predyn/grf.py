"""Ground-reaction-force conventions shared by the walk summary and validation.

One threshold decides when a foot is on the ground and one peak finder counts the maxima of a
vertical force, so that ``summary.json`` (:mod:`predyn.tasks.walk.summary`) and
``validation.json`` (:mod:`predyn.validation`) give the same stance, double support and peaks
for the same walk.
"""

from __future__ import annotations

import numpy as np

#: Vertical force (body weights) above which a foot is on the ground: stance, double support,
#: heel strike and toe off. 2 % of body weight (14 N for 70 kg) is of the order of the
#: 10-20 N force-plate thresholds with which gait labs detect their events.
CONTACT_THRESHOLD_BW = 0.02


def force_peaks(y: np.ndarray, prominence: float) -> np.ndarray:
    """Indices of the local maxima of ``y`` with at least ``prominence`` (y's units).

    The curve is padded with a zero at both ends, so that a force that starts or ends high
    (a stance cut by the window) still has its maximum there counted. The maxima and their
    prominences are those of ``scipy.signal.find_peaks`` (a flat top counts once, at its
    middle; the prominence is the height above the higher of the two lowest points between
    the peak and the nearest higher sample, or the end, on either side), computed here because
    importing scipy.signal costs 0.8 s, a sixth of a sagittal walk's wall time.
    """
    x = np.concatenate([[0.0], np.asarray(y, dtype=float).reshape(-1), [0.0]])
    n = x.size
    found = []
    i = 1
    while i < n - 1:
        if x[i - 1] < x[i]:
            ahead = i + 1
            while ahead < n - 1 and x[ahead] == x[i]:
                ahead += 1
            if x[ahead] < x[i]:
                peak = (i + ahead - 1) // 2
                if _prominence(x, peak) >= prominence:
                    found.append(peak)
                i = ahead
        i += 1
    return np.asarray(found, dtype=int) - 1


def _prominence(x: np.ndarray, peak: int) -> float:
    """How far ``x[peak]`` rises above the higher of its two bases (see :func:`force_peaks`)."""
    top = x[peak]
    bases = []
    for step in (-1, 1):
        i, low = peak, top
        while 0 <= i < x.size and x[i] <= top:
            low = min(low, x[i])
            i += step
        bases.append(low)
    return float(top - max(bases))
