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
    (a stance cut by the window) still has its maximum there counted.
    """
    from scipy.signal import find_peaks

    idx, _ = find_peaks(np.concatenate([[0.0], np.asarray(y, dtype=float), [0.0]]),
                        prominence=prominence)
    return idx - 1
