"""bi_intent.plots: the true-target band, the time axis fitted to the data, the legend outside."""
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_rgba

from bi_intent.plots import (BAND, legend_outside, object_colours, posterior_figure,
                             truth_spans)


def test_truth_spans_merge_runs_and_skip_frames_without_truth():
    t = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    spans = truth_spans(t, ["", "milk", "milk", "", "banana", "banana"])
    assert spans == [(0.1, 0.3, "milk"), (0.4, pytest.approx(0.6), "banana")]
    assert truth_spans([], []) == []


def legend_clear_of_axes(fig, legend):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    box = legend.get_window_extent(r)
    return all(not box.overlaps(ax.get_window_extent(r)) for ax in fig.axes)


def test_posterior_figure_band_axis_and_legend():
    t = np.arange(0, 2.0, 1 / 30) + 5.0          # a trajectory that does not start at 0
    truth = [""] * 10 + ["milk"] * (len(t) - 10)
    probs = np.tile([0.2, 0.5, 0.3], (len(t), 1))
    traj = SimpleNamespace(id="milk_01", t=t, target=truth)
    runs = {m: {"milk_01": probs} for m in ("a", "b")}
    fig = posterior_figure(traj, ["milk", "banana", "cereal"], runs, ["a", "b"])
    try:
        for ax in fig.axes:
            lo, hi = ax.get_xlim()
            assert lo <= t[0] and hi >= t[-1] and (hi - lo) < 1.2 * (t[-1] - t[0])
            bands = [p for p in ax.patches if p.get_y() == pytest.approx(BAND[0])]
            assert len(bands) == 1
            assert bands[0].get_x() == pytest.approx(t[10])
            assert bands[0].get_facecolor() == pytest.approx(to_rgba(object_colours(["milk"])["milk"]))
        assert legend_clear_of_axes(fig, fig.legends[0])
        labels = [x.get_text() for x in fig.legends[0].get_texts()]
        assert labels[:3] == ["P(milk)", "P(banana)", "P(cereal)"] and "true target" in labels[3]
    finally:
        plt.close(fig)


def test_legend_outside_adds_extras_once():
    fig, axes = plt.subplots(2, 1)
    for ax in axes:
        ax.plot([0, 1], [0, 1], label="P(x)")
    leg = legend_outside(fig, axes, [(plt.Line2D([], []), "replan")])
    try:
        assert [x.get_text() for x in leg.get_texts()][0] == "P(x)"
        assert [x.get_text() for x in leg.get_texts()][-1] == "replan"
        assert len(leg.get_texts()) == 3
        assert legend_clear_of_axes(fig, leg)
    finally:
        plt.close(fig)
