"""scripts/walk_studies.py: the rows of the studies."""

from __future__ import annotations

from tests.conftest import load_script


def test_a_mesh_row_is_refined_only_from_a_coarser_mesh() -> None:
    studies = load_script("walk_studies")
    assert studies.mesh_row(24, None) == ("24 intervals", {"transcription.nodes": 24})
    assert studies.mesh_row(12, 12) == ("12 intervals", {"transcription.nodes": 12})
    assert studies.mesh_row(36, 12) == ("36 from 12", {"transcription.nodes": 36,
                                                        "transcription.first_nodes": 12})


def test_x2_doubles_the_config_s_mesh() -> None:
    studies = load_script("walk_studies")
    data = {"transcription": {"nodes": 12}}
    assert studies.with_keys(data, {"transcription.nodes": "x2"}, "w.yaml")[
        "transcription"]["nodes"] == 24
    assert data["transcription"]["nodes"] == 12
