#!/usr/bin/python3
"""Draws the PNGs of tools/experiments and bench/fig13 from their CSVs.

    /usr/bin/python3 tools/plot.py DIR
    /usr/bin/python3 tools/plot.py fig13 CSV PNG [TITLE]

DIR/fig7-error.csv -> DIR/fig7-error.png (centre error over time for the
characteristic alphas, the paper's figure 7); DIR/fig7-alpha.csv ->
DIR/fig7-rms.png (RMS error and frames survived against alpha);
DIR/jitter.csv and DIR/occlusion.csv, when present -> DIR/limits.png
(largest error against the swept value, one line per seed).  fig13: the
CSV of bench/fig13 (frame,actual,estimated,us,cpu_us) -> PNG, the paper's
figure 13: vehicles in view, actual and estimated, over the frames, and
below it the time per frame (wall and CPU), TITLE on top.  Needs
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


def fig13(csv_path, png, title):
    rows = read(csv_path)
    frames = [int(r["frame"]) for r in rows]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 2]})
    ax.step(frames, [int(r["actual"]) for r in rows], where="mid",
            label="actual (truth)", linewidth=1.4)
    ax.step(frames, [int(r["estimated"]) for r in rows], where="mid",
            label="estimated (templatetrack in_view)", linewidth=1.4)
    ax.set_ylabel("vehicles in view")
    # Head room for the legend above the curves.
    top = max(max(int(r["actual"]), int(r["estimated"])) for r in rows)
    ax.set_ylim(0, top * 1.3 + 1)
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(loc="upper left", ncol=2)
    ax.grid(alpha=0.3)
    ax.set_title(title)
    ax2.plot(frames, [float(r["us"]) / 1000 for r in rows], linewidth=0.9,
             label="wall")
    ax2.plot(frames, [float(r["cpu_us"]) / 1000 for r in rows],
             linewidth=0.9, label="thread CPU")
    ax2.set_xlabel("frame")
    ax2.set_ylabel("ms per frame\n(vehicleextract + templatetrack)")
    ax2.set_ylim(bottom=0)
    ax2.legend(loc="upper right")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) in (4, 5) and sys.argv[1] == "fig13":
        try:
            fig13(sys.argv[2], sys.argv[3],
                  sys.argv[4] if len(sys.argv) == 5 else "figure 13")
        except OSError as e:
            sys.stderr.write("plot.py: %s\n" % e)
            return 1
        return 0
    if len(sys.argv) != 2:
        sys.stderr.write("usage: plot.py DIR | plot.py fig13 CSV PNG "
                         "[TITLE]\n")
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
