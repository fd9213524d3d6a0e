"""scripts/bench_figures.py: the tight layout as the reference, and nothing left patched."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest
from matplotlib.figure import Figure

from tests.conftest import load_script


@pytest.mark.parametrize("layout", ["fixed", "tight"])
def test_a_layout_is_drawn_as_named_and_the_figure_class_is_restored(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, layout: str) -> None:
    bench = load_script("bench_figures")
    plain = Figure.subplots_adjust
    calls: list[str] = []

    def figure(path: Path) -> None:
        from predyn.viz.plots import plt, save_png

        fig, ax = plt.subplots()
        ax.set_xlabel("a label whose extent the tight layout measures")
        fig.subplots_adjust(left=0.3, bottom=0.3)  # what the shipped figures call
        calls.append(f"{fig.subplotpars.left:.2f}")
        save_png(fig, path)

    monkeypatch.setattr(bench, "plot_gait", lambda cycle, out, *a: figure(out / "gait.png"))
    monkeypatch.setattr(bench, "plot_validation", lambda result, path: figure(path))
    monkeypatch.setattr(bench.walk, "foot_outlines", lambda pred: {})
    pred = SimpleNamespace(body_weight=700.0, config=SimpleNamespace(leading="right"))
    seconds = bench.draw(None, pred, {}, tmp_path, layout)  # (plot_gait patched: no cycle)
    assert seconds > 0 and (tmp_path / "gait.png").is_file()
    assert (tmp_path / "validation.png").is_file()
    # the fixed margins as given; the tight layout's own, not 0.30
    assert (calls == ["0.30", "0.30"]) == (layout == "fixed")
    assert Figure.subplots_adjust is plain
