"""scripts/kkt_reduction.py: eliminating unknowns through rows linear in them."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from tests.conftest import load_script


def _kkt(seed: int = 0):  # noqa: ANN202 - a small KKT with an eliminable (E, R) pair
    """Unknowns 0..7; rows 0..2 are x_{5+i} = (a random combination of x_0..x_4), so E =
    (5, 6, 7) through R = (0, 1, 2); row 3 an equality and row 4 an inequality on the rest."""
    script = load_script("kkt_reduction")
    rng = np.random.default_rng(seed)
    n, m = 8, 5
    W = rng.standard_normal((n, n))
    W = W + W.T
    A = np.zeros((m, n))
    A[:3, :5] = rng.standard_normal((3, 5))
    A[[0, 1, 2], [5, 6, 7]] = [-2.0, -1.5, -0.5]
    A[3] = rng.standard_normal(n)
    A[4] = rng.standard_normal(n)
    kkt = script.KKT(sp.csc_matrix(W), sp.csr_matrix(A), np.array([0, 0, 0, 0, -1.0]),
                     np.array([0, 0, 0, 0, 1.0]), np.ones(n, bool))
    return script, kkt, np.array([5, 6, 7]), np.array([0, 1, 2])


def test_the_reduced_newton_step_is_the_full_ones() -> None:
    script, kkt, E, R = _kkt()
    assert script.newton_check(kkt, E, R) < 1e-10
    red, kept = script.eliminate(kkt, E, R, keep_bounds_as_rows=False)
    assert red.W.shape == (5, 5) and red.A.shape == (2, 5)
    assert list(kept) == [0, 1, 2, 3, 4]
    assert red.shape == (5, 1, 1)


def test_bounds_of_the_eliminated_unknowns_become_rows_when_kept() -> None:
    script, kkt, E, R = _kkt(1)
    red, _ = script.eliminate(kkt, E, R, keep_bounds_as_rows=True)
    assert red.A.shape == (5, 5)  # the two other rows and one per bounded E
    assert np.all(red.lbg[2:] == -1.0) and np.all(red.ubg[2:] == 1.0)


def test_the_reduced_pattern_keeps_entries_that_are_zero_at_the_iterate() -> None:
    """A structural zero of W (stored, value 0 at this iterate) stays in the reduced
    pattern: MUMPS orders and factorizes the derivatives' pattern, not one iterate's
    values. W here: the kept unknowns' diagonal, and x_5's curvature stored as 0."""
    script, kkt, E, R = _kkt(2)
    rows, cols = list(range(5)) + [5], list(range(5)) + [5]
    kkt.W = sp.csc_matrix((np.array([1.0] * 5 + [0.0]), (rows, cols)), shape=(8, 8))
    assert kkt.W.nnz == 6
    red, _ = script.eliminate(kkt, E, R, keep_bounds_as_rows=False)
    # x_5 = T_0 y with T_0 dense in x_0..x_4: its (zero) curvature reaches all 25 pairs
    assert red.W.nnz == 25
    assert np.allclose(red.W.toarray(), np.eye(5))
