#!/usr/bin/python3
"""Draws the PNGs of bench/experiments from the CSVs it wrote.

    /usr/bin/python3 bench/plot.py DIR

DIR/fig7-error.csv -> DIR/fig7-error.png (centre error over time for the
characteristic alphas, the paper's figure 7); DIR/fig7-alpha.csv ->
DIR/fig7-rms.png (RMS error and frames survived against alpha);
DIR/jitter.csv and DIR/occlusion.csv, when present -> DIR/limits.png
(largest error against the swept value, one line per seed).  Needs
Debian's python3-matplotlib (scripts/deps.sh bench).  Exit status 0, 1 if
a CSV is missing or matplotlib is not installed.
"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")  # no display: files only
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("plot.py: matplotlib is missing (apt-get install "
                     "python3-matplotlib)\n")
    sys.exit(1)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fig7_error(d):
    rows = read(os.path.join(d, "fig7-error.csv"))
    frames = [int(r["frame"]) for r in rows]
    alphas = [k[4:] for k in rows[0] if k.startswith("err_")]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for a in alphas:
        ax.plot(frames, [float(r["err_" + a]) for r in rows],
                label="alpha %s" % a, linewidth=1.2)
    ax.axhline(20, color="grey", linestyle=":", linewidth=1)
    ax.set_xlabel("frame")
    ax.set_ylabel("centre error (pixels)")
    ax.set_title("U-turn, 640x480: centre error over time (figure 7)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig7-error.png"), dpi=100)
    plt.close(fig)


def fig7_rms(d):
    rows = read(os.path.join(d, "fig7-alpha.csv"))
    # the grid only (0.005 + 0.01 k): 0.500 is an extra value at the end
    rows = [r for r in rows if round(float(r["alpha"]) * 1000) % 10 == 5]
    alpha = [float(r["alpha"]) for r in rows]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(alpha, [float(r["rms"]) for r in rows], "o-", markersize=3,
            label="RMS centre error")
    ax.set_xlabel("alpha")
    ax.set_ylabel("RMS centre error (pixels)")
    ax2 = ax.twinx()
    ax2.plot(alpha, [int(r["survived"]) for r in rows], "s-", color="C1",
             markersize=2, linewidth=0.8, label="frames survived")
    ax2.set_ylabel("frames before the error first exceeds 20 px")
    ax.set_title("U-turn, 640x480: RMS error and survival against alpha")
    ax.grid(alpha=0.3)
    fig.legend(loc="center right")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig7-rms.png"), dpi=100)
    plt.close(fig)


def limits(d):
    paths = [(name, os.path.join(d, name + ".csv"))
             for name in ("jitter", "occlusion")]
    paths = [(n, p) for n, p in paths if os.path.exists(p)]
    if not paths:
        return
    fig, axes = plt.subplots(1, len(paths), figsize=(5 * len(paths), 4))
    if len(paths) == 1:
        axes = [axes]
    for ax, (name, p) in zip(axes, paths):
        rows = read(p)
        for seed in sorted({r["seed"] for r in rows}, key=int):
            sel = [r for r in rows if r["seed"] == seed]
            ax.semilogy([float(r["value"]) for r in sel],
                        [max(float(r["max"]), 0.1) for r in sel], "o-",
                        markersize=3, label="seed %s" % seed)
        ax.axhline(5, color="grey", linestyle=":", linewidth=1)
        ax.set_xlabel("gust (pixels in one frame)" if name == "jitter"
                      else "template fraction occluded")
        ax.set_ylabel("largest centre error (pixels)")
        ax.set_title("single car: " + name)
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "limits.png"), dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: plot.py DIR\n")
        return 2
    d = sys.argv[1]
    try:
        fig7_error(d)
        fig7_rms(d)
        limits(d)
    except OSError as e:
        sys.stderr.write("plot.py: %s\n" % e)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
