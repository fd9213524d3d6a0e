"""scripts/walk_studies.py: the rows of the studies."""

from __future__ import annotations

from tests.conftest import load_script


def test_a_mesh_row_is_refined_only_from_a_coarser_mesh() -> None:
    studies = load_script("walk_studies")
    direct = {"transcription.first_nodes": None}  # (whatever the config refines from)
    assert studies.mesh_row(24, None) == ("24 intervals", {"transcription.nodes": 24} | direct)
    assert studies.mesh_row(12, 12) == ("12 intervals", {"transcription.nodes": 12} | direct)
    assert studies.mesh_row(36, 12) == ("36 from 12", {"transcription.nodes": 36,
                                                        "transcription.first_nodes": 12})


def test_a_direct_row_of_a_config_that_refines_is_a_valid_config() -> None:
    """The shipped walk refines 24 intervals from 12: its 12-interval row solves 12 directly."""
    from predyn.config.loader import config_from_data, read_yaml
    from tests.conftest import WALK55_CONFIG

    studies = load_script("walk_studies")
    _, keys = studies.mesh_row(12, None)
    data = studies.with_keys(read_yaml(WALK55_CONFIG), keys, str(WALK55_CONFIG))
    cfg = config_from_data(data, WALK55_CONFIG)
    assert cfg.transcription.nodes == 12 and cfg.transcription.first_nodes is None


def test_x2_doubles_the_config_s_mesh() -> None:
    studies = load_script("walk_studies")
    data = {"transcription": {"nodes": 12}}
    assert studies.with_keys(data, {"transcription.nodes": "x2"}, "w.yaml")[
        "transcription"]["nodes"] == 24
    assert data["transcription"]["nodes"] == 12
