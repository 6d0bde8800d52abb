#!/usr/bin/env python3
"""The SLAM benchmark's trajectories as a picture, from bench slam's output directory.

    scripts/acslam bench slam --out DIR     (runs this script at the end, quietly)
    scripts/slam_plot.py DIR [--out FILE] [--quiet]

Reads DIR/trajectories.csv and DIR/keyframes.csv and writes FILE (default
DIR/trajectories.png): one column per agent. Top: the true path (black), the final keyframe
poses after every loop closure (green), the online estimate with loop closure (blue) and the
twin's without (red, thin), all in the agent's start frame as the CSVs hold them. Bottom: the
online position error over time with and without loop closure, the stretches the tracker was
LOST shaded, and the RMSEs in the title (online, in the start frame, as bench slam's `ATE RMSE`).
Needs Debian's python3-numpy and python3-matplotlib. Exit 2 with one line on bad input.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TRAJ_COLUMNS = ("agent", "t", "state", "x", "y", "no_lc_x", "no_lc_y", "true_x", "true_y")
KF_COLUMNS = ("agent", "t", "x", "y", "true_x", "true_y")


def fail(msg):
    print("slam_plot: error: " + msg, file=sys.stderr)
    sys.exit(2)


def read(path, columns):
    if not os.path.isfile(path):
        fail(f"{path}: no such file (the output of scripts/acslam bench slam --out DIR)")
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            fail(f"{path}: missing column(s) {', '.join(missing)}")
        rows = list(reader)
    agents = {}
    for n, r in enumerate(rows, start=2):
        try:
            values = {c: (r[c] if c in ("agent", "state") else float(r[c])) for c in columns}
        except (TypeError, ValueError):
            fail(f"{path}: line {n}: not a number in {', '.join(c for c in columns if c not in ('agent', 'state'))}")
        if any(isinstance(v, float) and not math.isfinite(v) for v in values.values()):
            fail(f"{path}: line {n}: a value is not finite")
        agents.setdefault(values["agent"], []).append(values)
    if not agents:
        fail(f"{path}: no rows")
    return agents


def lost_spans(t, lost):
    """(start, end) of every run of LOST frames."""
    spans, start = [], None
    for k in range(len(t)):
        if lost[k] and start is None:
            start = t[k]
        if start is not None and (not lost[k] or k == len(t) - 1):
            spans.append((start, t[k]))
            start = None
    return spans


def main(argv):
    ap = argparse.ArgumentParser(description="Plot bench slam's trajectories and errors.")
    ap.add_argument("dir", help="bench slam's --out directory")
    ap.add_argument("--out", help="the PNG to write (default DIR/trajectories.png)")
    ap.add_argument("--quiet", action="store_true", help="print nothing on success")
    a = ap.parse_args(argv)
    traj = read(os.path.join(a.dir, "trajectories.csv"), TRAJ_COLUMNS)
    kfs = read(os.path.join(a.dir, "keyframes.csv"), KF_COLUMNS)
    names = sorted(traj)
    fig, axes = plt.subplots(2, len(names), figsize=(5.2 * len(names), 9.0), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.3]})
    for col, name in enumerate(names):
        rows = traj[name]
        g = {c: np.array([r[c] for r in rows]) for c in TRAJ_COLUMNS if c not in ("agent", "state")}
        lost = np.array([r["state"] != "ok" for r in rows])
        err = np.hypot(g["x"] - g["true_x"], g["y"] - g["true_y"])
        err_no = np.hypot(g["no_lc_x"] - g["true_x"], g["no_lc_y"] - g["true_y"])
        top, bottom = axes[0][col], axes[1][col]
        top.plot(g["true_x"], g["true_y"], color="black", lw=1.6, label="truth")
        top.plot(g["no_lc_x"], g["no_lc_y"], color="#d62728", lw=0.7, alpha=0.8, label="online, no loop closure")
        top.plot(g["x"], g["y"], color="#1f77b4", lw=0.9, label="online")
        k = kfs.get(name, [])
        if k:
            top.scatter([r["x"] for r in k], [r["y"] for r in k], s=2, color="#2ca02c", zorder=3,
                        label="keyframes, final")
        top.set_aspect("equal", adjustable="datalim")
        top.set_title(name)
        top.set_xlabel("x (m, start frame)")
        top.set_ylabel("y (m)")
        top.grid(alpha=0.3)
        top.legend(loc="best", fontsize=7)
        for s, e in lost_spans(g["t"], lost):
            bottom.axvspan(s, e, color="#ff7f0e", alpha=0.25, lw=0)
        bottom.plot(g["t"], err_no, color="#d62728", lw=0.7, label="no loop closure")
        bottom.plot(g["t"], err, color="#1f77b4", lw=0.9, label="with loop closure")
        rmse = math.sqrt(float(np.mean(err ** 2)))
        rmse_no = math.sqrt(float(np.mean(err_no ** 2)))
        bottom.set_title(f"online error: RMSE {rmse:.3f} m ({rmse_no:.3f} m without); LOST shaded", fontsize=9)
        bottom.set_xlabel("t (s)")
        bottom.set_ylabel("position error (m)")
        bottom.grid(alpha=0.3)
        bottom.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    out = a.out or os.path.join(a.dir, "trajectories.png")
    try:
        fig.savefig(out, dpi=80)
    except OSError as e:
        fail(f"{out}: {e.strerror or e}")
    if not a.quiet:
        print(f"slam_plot: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
