#!/usr/bin/python3
"""Figure of experiment runs: coverage over time of each run (all agents solid, ground robots
dashed) and each run's final map (map.png), side by side.

usage: scripts/plot_runs.py RUN_DIR [RUN_DIR ...] --out FIGURE.png

Each RUN_DIR is an output folder of `scripts/acslam run` / acslam_experiment (it must hold
timeseries.csv, summary.json and map.png). Needs Debian's python3-matplotlib and python3-numpy.
"""
import argparse
import csv
import json
import os
import sys


def fail(msg):
    print("plot_runs: error: " + msg, file=sys.stderr)
    sys.exit(2)


def load(run):
    for f in ("timeseries.csv", "summary.json", "map.png"):
        if not os.path.isfile(os.path.join(run, f)):
            fail("%s: missing %s (not a finished run folder?)" % (run, f))
    with open(os.path.join(run, "summary.json")) as fh:
        try:
            summary = json.load(fh)
        except json.JSONDecodeError as e:
            fail("%s/summary.json: %s" % (run, e))
    t, cov, ground = [], [], []
    with open(os.path.join(run, "timeseries.csv")) as fh:
        for row in csv.DictReader(fh):
            try:
                t.append(float(row["t"]))
                cov.append(float(row["coverage_pct"]))
                ground.append(float(row["coverage_ground_pct"]))
            except (KeyError, ValueError) as e:
                fail("%s/timeseries.csv: bad row (%s)" % (run, e))
    return summary, t, cov, ground


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    data = [load(r) for r in a.runs]
    n = len(data)
    fig = plt.figure(figsize=(4.2 * (n + 1), 4.4))
    ax = fig.add_subplot(1, n + 1, 1)
    for (s, t, cov, ground), colour in zip(data, ["C0", "C1", "C2", "C3", "C4", "C5"] * 10):
        label = "%s (seed %s)" % (s["method"], s["seed"])
        ax.plot(t, cov, color=colour, label=label + ", all agents")
        ax.plot(t, ground, color=colour, linestyle="--", label=label + ", ground robots")
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("explored share of the true free floor (%)")
    ax.set_ylim(0, 102)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("coverage, %s" % data[0][0]["world"])
    for k, (s, _, _, _) in enumerate(data):
        m = fig.add_subplot(1, n + 1, k + 2)
        m.imshow(mpimg.imread(os.path.join(a.runs[k], "map.png")))
        m.set_axis_off()
        m.set_title("%s: %.1f %% (ground %.1f %%)" % (s["method"], s["coverage_pct"], s["coverage_ground_pct"]), fontsize=9)
    fig.tight_layout()
    out_dir = os.path.dirname(os.path.abspath(a.out))
    if not os.path.isdir(out_dir):
        fail("%s: the folder does not exist" % out_dir)
    fig.savefig(a.out, dpi=90)
    print("wrote " + a.out)


if __name__ == "__main__":
    main()
