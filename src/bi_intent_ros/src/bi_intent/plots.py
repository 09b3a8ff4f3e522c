"""evaluate --plots: a confusion-matrix PNG per method and posterior-over-time PNGs."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = ("tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple", "tab:brown")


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


def posterior_png(traj, labels, runs, methods, path):
    fig, axes = plt.subplots(len(methods), 1, figsize=(6.4, 1.7 * len(methods) + 0.5), dpi=110, sharex=True)
    axes = np.atleast_1d(axes)
    t = traj.t
    for ax, m in zip(axes, methods):
        probs = runs[m][traj.id]
        for j, name in enumerate(labels):
            ax.plot(t, probs[:, j], color=COLORS[j % len(COLORS)], label=name, lw=1.4)
        # true target as a coloured band at the top
        for k in range(len(t) - 1):
            if traj.target[k]:
                j = labels.index(traj.target[k])
                ax.axvspan(t[k], t[k + 1], ymin=1.04 / 1.12, ymax=1.0, color=COLORS[j % len(COLORS)], lw=0)
        ax.set_ylim(0, 1.12)
        ax.set_ylabel("P", fontsize=8)
        ax.set_title(m, fontsize=8, loc="left")
    axes[0].legend(fontsize=7, ncol=len(labels), loc="center right")
    axes[-1].set_xlabel(f"t (s), {traj.id}; band = true target")
    fig.tight_layout()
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
