"""Multipliers of one NLP fitted to another with the same unknowns, block by block."""

import numpy as np

from predyn.solve.multipliers import BLOCK_NAMES, fitted, with_layout

SOURCE = [("dynamics", 2), ("contact", 3)]


def _lam(blocks=SOURCE, lam_g=(1.0, 2.0, 3.0, 4.0, 5.0)):
    return with_layout(np.array([0.5, -0.5]), np.array(lam_g), blocks)


def test_the_same_shape_is_taken_as_it_is():
    lam = _lam()
    got, new = fitted(lam, 2, 5, SOURCE)
    assert got is lam and new == 0
    # (a set without its layout, as an old library entry's, fits the same shape too)
    bare = {"lam_x": lam["lam_x"], "lam_g": lam["lam_g"]}
    assert fitted(bare, 2, 5, None)[0] is bare


def test_an_added_block_starts_at_zero_and_the_others_keep_their_values():
    target = [("dynamics", 2), ("foot_distance", 2), ("contact", 3)]
    got, new = fitted(_lam(), 2, 7, target)
    assert new == 2
    np.testing.assert_array_equal(got["lam_g"], [1, 2, 0, 0, 3, 4, 5])
    np.testing.assert_array_equal(got["lam_x"], [0.5, -0.5])
    assert list(got[BLOCK_NAMES]) == ["dynamics", "foot_distance", "contact"]


def test_a_dropped_block_is_left_out():
    got, new = fitted(_lam(), 2, 3, [("contact", 3)])
    assert new == 0
    np.testing.assert_array_equal(got["lam_g"], [3, 4, 5])


def test_a_block_of_another_size_starts_at_zero():
    got, new = fitted(_lam(), 2, 6, [("dynamics", 3), ("contact", 3)])
    np.testing.assert_array_equal(got["lam_g"], [0, 0, 0, 3, 4, 5])
    assert new == 3


def test_repeated_names_are_matched_in_order():
    source = [("row", 1), ("gap", 1), ("row", 1)]
    got, new = fitted(_lam(source, (7.0, 8.0, 9.0)), 2, 4,
                      [("row", 1), ("gap", 1), ("extra", 1), ("row", 1)])
    np.testing.assert_array_equal(got["lam_g"], [7, 8, 0, 9])
    assert new == 1


def test_what_cannot_fit_is_not_used():
    # other unknowns; no block in common; no layout
    assert fitted(_lam(), 3, 5, SOURCE) == (None, 0)
    assert fitted(_lam(), 2, 4, [("dynamics", 4)]) == (None, 0)
    bare = {"lam_x": np.zeros(2), "lam_g": np.zeros(5)}
    assert fitted(bare, 2, 7, [("dynamics", 2), ("new", 2), ("contact", 3)]) == (None, 0)
    assert fitted(None, 2, 5, SOURCE) == (None, 0)


def test_a_saved_set_reads_back_with_its_layout_and_none_clears_the_folder(tmp_path):
    from predyn.solve.multipliers import BLOCK_ROWS, MULTIPLIERS_FILE, load, save

    assert load(tmp_path) is None  # (nothing saved)
    lam = _lam()
    assert save(tmp_path, lam) == tmp_path / MULTIPLIERS_FILE
    got = load(tmp_path)
    assert set(got) == set(lam)
    for key in ("lam_x", "lam_g", BLOCK_ROWS):
        np.testing.assert_array_equal(got[key], lam[key])
    assert [str(n) for n in got[BLOCK_NAMES]] == [name for name, _ in SOURCE]
    assert fitted(got, 2, 5, SOURCE)[0] is got  # (a start for the same NLP, as saved)
    assert [p.name for p in tmp_path.iterdir()] == [MULTIPLIERS_FILE]  # (no temporary)
    # another solve without multipliers leaves no stale set beside its solution
    assert save(tmp_path, None) is None and load(tmp_path) is None
    assert not any(tmp_path.iterdir())
    np.savez(tmp_path / MULTIPLIERS_FILE, lam_x=lam["lam_x"])  # (a file without lam_g)
    assert load(tmp_path) is None
    save(tmp_path, lam)
    data = (tmp_path / MULTIPLIERS_FILE).read_bytes()
    (tmp_path / MULTIPLIERS_FILE).write_bytes(data[: len(data) // 2])  # (cut short)
    assert load(tmp_path) is None
