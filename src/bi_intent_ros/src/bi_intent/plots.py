"""evaluate --plots: a confusion-matrix PNG per method and posterior-over-time PNGs; and the
pieces every posterior plot of the workspace is drawn with (the demo's report uses them too).

A posterior panel: one line per object, the true target as a band of the object's colour along
the top of the panel (white where there is no ground truth), the time axis fitted to the data,
and the legend outside the data, at the right of the figure.
"""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = ("tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple", "tab:brown")
BAND = (1.03, 0.08)     # the true-target band: from y = 1.03, 0.08 high (posterior axis units)
Y_TOP = BAND[0] + BAND[1] + 0.01


def object_colours(names):
    """{name: colour}, in the order given (the same object keeps its colour across panels)."""
    return {n: COLORS[k % len(COLORS)] for k, n in enumerate(names)}


def truth_spans(t, truth):
    """[(start, end, name)] of the runs of a constant, non-empty ground truth; frame k covers
    t[k] to t[k+1] (the last frame: the median frame period)."""
    t = np.asarray(t, float)
    if len(t) == 0:
        return []
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    ends = np.append(t[1:], t[-1] + dt)
    spans = []
    for k, name in enumerate(truth):
        if not name:
            continue
        if spans and spans[-1][2] == name and spans[-1][1] == t[k]:
            spans[-1] = (spans[-1][0], float(ends[k]), name)
        else:
            spans.append((float(t[k]), float(ends[k]), name))
    return spans


def posterior_panel(ax, t, probs, names, truth, colours, title=""):
    """Draw one posterior panel; returns the (lo, hi) time range of the data drawn."""
    t = np.asarray(t, float)
    probs = np.asarray(probs, float).reshape(len(t), -1) if len(t) else np.zeros((0, len(names)))
    for j, name in enumerate(names):
        ax.plot(t, probs[:, j], color=colours[name], lw=1.4, label=f"P({name})")
    for a, b, name in truth_spans(t, truth):
        ax.add_patch(plt.Rectangle((a, BAND[0]), b - a, BAND[1], color=colours.get(name, "0.5"),
                                   lw=0, clip_on=False))
    ax.axhline(1.0, color="0.85", lw=0.6, zorder=0)
    ax.set_ylim(0, Y_TOP)
    ax.set_yticks([0, 0.5, 1])
    ax.set_ylabel("posterior", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9, loc="left")
    return (float(t[0]), float(t[-1])) if len(t) else (0.0, 1.0)


def fit_time_axis(ax, lo, hi, margin=0.04):
    span = max(hi - lo, 1e-3)
    ax.set_xlim(lo - margin * span, hi + margin * span)


def legend_outside(fig, axes, extra=()):
    """One legend for the figure, at its right, outside every panel: the objects' lines, the
    band, and any `extra` (handle, label) pairs. Returns the legend."""
    handles, labels = [], []
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels and not lab.startswith("_"):
                handles.append(h)
                labels.append(lab)
    band = mpatches.Patch(facecolor="0.6", label="true target: the band\nat the top, in the\nobject's colour")
    for h, lab in [(band, band.get_label()), *extra]:
        handles.append(h)
        labels.append(lab)
    fig.tight_layout(rect=(0, 0, 0.8, 1))
    return fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(0.8, 0.98), fontsize=7,
                      frameon=False)


def confusion_png(conf, labels, title, path):
    conf = np.asarray(conf, float)
    rows = conf.sum(axis=1, keepdims=True)
    frac = np.divide(conf, rows, out=np.zeros_like(conf), where=rows > 0)
    fig, ax = plt.subplots(figsize=(3.8, 3.4), dpi=110)
    ax.imshow(frac, cmap="Blues", vmin=0, vmax=1)
    for i in range(len(labels)):
        for j in range(len(labels)):
            ax.text(j, i, f"{int(conf[i, j])}\n{100 * frac[i, j]:.0f}%", ha="center", va="center",
                    fontsize=8, color="white" if frac[i, j] > 0.6 else "black")
    ax.set_xticks(range(len(labels)), labels)
    ax.set_yticks(range(len(labels)), labels)
    ax.set_xlabel("predicted")
    ax.set_ylabel("true")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def posterior_figure(traj, labels, runs, methods):
    """One panel per method over one trajectory (the same time axis: the same frames)."""
    fig, axes = plt.subplots(len(methods), 1, figsize=(8.4, 1.45 * len(methods) + 0.7), dpi=110,
                             sharex=True, squeeze=False)
    axes = axes[:, 0]
    colours = object_colours(labels)
    lo, hi = 0.0, 1.0
    for ax, m in zip(axes, methods):
        lo, hi = posterior_panel(ax, traj.t, runs[m][traj.id], labels, traj.target, colours, m)
    fit_time_axis(axes[-1], lo, hi)
    axes[-1].set_xlabel(f"t (s) in trajectory {traj.id}")
    legend_outside(fig, axes)
    return fig


def posterior_png(traj, labels, runs, methods, path):
    fig = posterior_figure(traj, labels, runs, methods)
    fig.savefig(path)
    plt.close(fig)


def write_plots(ds, result, runs, out_dir, n_trajectories=4):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    labels = result["labels"]
    files = []
    for name, conf in result["confusion"].items():
        m = result["methods"][name]
        f = out / f"confusion_{name}.png"
        confusion_png(conf, labels, f"{name}: acc {m['accuracy']:.1f}%  F1 {m['f1']:.1f}%", f)
        files.append(f)
    tests = ds.split("test")
    # a few test trajectories spread over the targets (sorted ids, first of each target first)
    picked, seen = [], set()
    for tr in tests:
        if tr.main_target not in seen:
            picked.append(tr)
            seen.add(tr.main_target)
    for tr in tests:
        if len(picked) >= n_trajectories:
            break
        if tr not in picked:
            picked.append(tr)
    methods = list(result["methods"])
    for tr in picked[:n_trajectories]:
        f = out / f"posterior_{tr.id}.png"
        posterior_png(tr, labels, runs, methods, f)
        files.append(f)
    return files
