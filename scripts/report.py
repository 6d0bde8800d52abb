#!/usr/bin/python3
"""Figures and a Markdown report of a campaign folder (scripts/campaign.py's layout).

usage: scripts/report.py DIR [--out REPORT_DIR]

Reads DIR/<world>/<method>/seed_<N>/{summary.json,timeseries.csv,merged_map.yaml} and, when
present, DIR/<world>/oracle.json; writes into REPORT_DIR (default DIR/report):
  coverage.png   coverage vs time, mean +- SD band per method, ground robots and all agents, a
                 column per world
  iou_area.png   IoU map area vs time, mean +- SD per method
  frontiers.png  frontier points per decision cycle (all robots) detected, after the robots'
                 filters and after the server, mean over seeds with a 60 s running average
  dopt.png       edge D-optimality per robot over time (mean over seeds, log scale)
  goals.png      the exploration goals of every seed over the first seed's merged map
  report.md      tables (mean +- SD and 95 % confidence intervals): map quality, re-localizations
                 per run and robot, coverage at 5 / 10 / 15 min, T90 and T90 / T_oracle, and paired
                 tests between methods over the seeds they share (paired t-test, Wilcoxon)
Needs Debian's python3-numpy, python3-matplotlib and python3-scipy. Exit 2 when DIR holds no run.
"""
import argparse
import csv
import json
import math
import os
import sys
import warnings

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from scipy import stats  # noqa: E402

CHECKPOINTS = (300.0, 600.0, 900.0)
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]


def fail(msg):
    print("report: error: " + msg, file=sys.stderr)
    sys.exit(2)


class RunData:
    def __init__(self, world, method, seed, folder):
        self.world, self.method, self.seed, self.folder = world, method, seed, folder
        with open(os.path.join(folder, "summary.json")) as fh:
            self.summary = json.load(fh)
        with open(os.path.join(folder, "timeseries.csv")) as fh:
            rows = list(csv.DictReader(fh))
        if not rows:
            raise ValueError("timeseries.csv has no rows")
        self.columns = list(rows[0].keys())
        self.t = np.array([float(r["t"]) for r in rows])
        self.rows = rows
        self.robots = [c[: -len("_dopt")] for c in self.columns if c.endswith("_dopt")]

    def series(self, column):
        return np.array([float(r[column]) for r in self.rows])

    def frontier_series(self):
        """(detected, after the robots' filters, after the server) summed over the robots."""
        det = np.zeros(len(self.t))
        filt = np.zeros(len(self.t))
        serv = np.zeros(len(self.t))
        for r in self.robots:
            cols = [c for c in self.columns if c.startswith(r + "_after_") and c != r + "_after_server"]
            det += self.series(r + "_frontiers_detected")
            filt += self.series(cols[-1]) if cols else self.series(r + "_frontiers_detected")
            serv += self.series(r + "_after_server")
        return det, filt, serv

    def at(self, column, t):
        if t > self.t[-1] + 1e-6:
            return None
        return float(np.interp(t, self.t, self.series(column)))


def discover(root):
    runs, failed, problems = [], {}, []
    for world in sorted(os.listdir(root)):
        wdir = os.path.join(root, world)
        if not os.path.isdir(wdir) or world.startswith(".") or world in ("report", "uav_surveys"):
            continue
        for method in sorted(os.listdir(wdir)):
            mdir = os.path.join(wdir, method)
            if not os.path.isdir(mdir) or method.startswith(".") or method == "oracle":
                continue
            for f in sorted(os.listdir(mdir)):
                path = os.path.join(mdir, f)
                if f.endswith(".failed"):
                    failed.setdefault((world, method), []).append(f)
                    continue
                if not f.startswith("seed_") or not os.path.isfile(os.path.join(path, "summary.json")):
                    continue
                try:
                    runs.append(RunData(world, method, int(f[5:]), path))
                except (OSError, ValueError, KeyError) as e:
                    problems.append("%s: %s" % (path, e))
    return runs, failed, problems


def oracle(root, world):
    path = os.path.join(root, world, "oracle.json")
    if not os.path.isfile(path):
        return None
    with open(path) as fh:
        return json.load(fh)


# --- statistics ---------------------------------------------------------------------------

def describe(values):
    """(n, mean, sd, ci95 half-width) of the non-None values."""
    v = np.array([x for x in values if x is not None], dtype=float)
    n = len(v)
    if n == 0:
        return 0, float("nan"), float("nan"), float("nan")
    mean = float(v.mean())
    if n == 1:
        return 1, mean, float("nan"), float("nan")
    sd = float(v.std(ddof=1))
    return n, mean, sd, float(stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n))


def fmt(values, digits=1):
    n, mean, sd, ci = describe(values)
    if n == 0:
        return "n/a"
    if n == 1:
        return "%.*f (n=1)" % (digits, mean)
    return "%.*f +- %.*f [%.*f, %.*f]" % (digits, mean, digits, sd, digits, mean - ci, digits, mean + ci)


def paired(a, b):
    """Paired tests of two {seed: value} maps over their common seeds: (n, mean diff, p_t, p_w)."""
    seeds = sorted(set(a) & set(b))
    x = np.array([a[s] for s in seeds], dtype=float)
    y = np.array([b[s] for s in seeds], dtype=float)
    n = len(seeds)
    if n < 2:
        return n, float(np.mean(x - y)) if n else float("nan"), float("nan"), float("nan")
    d = x - y
    if np.allclose(d, 0):
        return n, 0.0, 1.0, 1.0
    p_t = float(stats.ttest_rel(x, y).pvalue) if np.std(d) > 0 else 0.0
    try:
        with warnings.catch_warnings():  # small samples with ties: scipy falls back to the normal approximation
            warnings.simplefilter("ignore")
            p_w = float(stats.wilcoxon(x, y).pvalue)
    except ValueError:
        p_w = float("nan")
    return n, float(d.mean()), p_t, p_w


def pfmt(p):
    if p != p:
        return "n/a"
    return ("%.3f" % p) + (" *" if p < 0.05 else "")


# --- figures ------------------------------------------------------------------------------

def grid_mean(runs, column_fn, step=5.0):
    tmax = min(r.t[-1] for r in runs)
    grid = np.arange(0.0, tmax + 1e-9, step)
    ys = np.array([np.interp(grid, r.t, column_fn(r)) for r in runs])
    return grid, ys.mean(axis=0), (ys.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros(len(grid)))


def by(runs, world=None, method=None):
    return [r for r in runs if (world is None or r.world == world) and (method is None or r.method == method)]


def method_color(methods, m):
    return COLORS[methods.index(m) % len(COLORS)]


def fig_coverage(runs, worlds, methods, path):
    fig, axes = plt.subplots(2, len(worlds), figsize=(5.5 * len(worlds), 7), squeeze=False)
    for j, w in enumerate(worlds):
        for i, (col, label) in enumerate((("coverage_ground_pct", "ground robots"), ("coverage_pct", "all agents"))):
            ax = axes[i][j]
            for m in methods:
                rs = by(runs, w, m)
                if not rs:
                    continue
                g, mean, sd = grid_mean(rs, lambda r: r.series(col))
                c = method_color(methods, m)
                ax.plot(g / 60, mean, color=c, label="%s (n=%d)" % (m, len(rs)))
                ax.fill_between(g / 60, mean - sd, mean + sd, color=c, alpha=0.2)
            ax.set_title("%s: coverage, %s" % (w, label))
            ax.set_xlabel("time (min)")
            ax.set_ylabel("coverage (%)")
            ax.set_ylim(0, 102)
            ax.grid(alpha=0.3)
            ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_iou(runs, worlds, methods, path):
    fig, axes = plt.subplots(1, len(worlds), figsize=(5.5 * len(worlds), 3.8), squeeze=False)
    for j, w in enumerate(worlds):
        ax = axes[0][j]
        for m in methods:
            rs = by(runs, w, m)
            if not rs:
                continue
            g, mean, sd = grid_mean(rs, lambda r: r.series("iou_area_m2"))
            c = method_color(methods, m)
            ax.plot(g / 60, mean, color=c, label=m)
            ax.fill_between(g / 60, mean - sd, mean + sd, color=c, alpha=0.2)
        ax.set_title("%s: IoU map area" % w)
        ax.set_xlabel("time (min)")
        ax.set_ylabel("area (m2)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def running_average(t, y, window):
    out = np.empty(len(y))
    for k in range(len(y)):
        sel = (t > t[k] - window) & (t <= t[k])
        out[k] = y[sel].mean()
    return out


def world_method_grid(runs, worlds, methods, path, title, draw, height=3.4):
    """A panel per world (rows) and method (columns); draw(ax, runs of the panel) fills it."""
    fig, axes = plt.subplots(len(worlds), len(methods), figsize=(4.5 * len(methods), height * len(worlds)), squeeze=False)
    for i, w in enumerate(worlds):
        for j, m in enumerate(methods):
            ax = axes[i][j]
            rs = sorted(by(runs, w, m), key=lambda r: r.seed)
            ax.set_title("%s / %s%s" % (w, m, title(rs)))
            if rs:
                draw(ax, rs)
                ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def fig_frontiers(runs, worlds, methods, path):
    def draw(ax, rs):
        for k, (label, c) in enumerate((("detected", "#7f7f7f"), ("after robots' filters", "#1f77b4"),
                                        ("after server", "#d62728"))):
            g, mean, _ = grid_mean(rs, lambda r, k=k: r.frontier_series()[k])
            ax.plot(g / 60, mean, color=c, alpha=0.25, lw=0.8)
            ax.plot(g / 60, running_average(g, mean, 60.0), color=c, label=label + " (60 s avg)")
        ax.set_yscale("symlog", linthresh=10)
        ax.set_xlabel("time (min)")
        ax.set_ylabel("frontier points")
        ax.grid(alpha=0.3)
    world_method_grid(runs, worlds, methods, path, lambda rs: "", draw)


def fig_dopt(runs, worlds, methods, path):
    def draw(ax, rs):
        for k, robot in enumerate(rs[0].robots):
            g, mean, _ = grid_mean(rs, lambda r, robot=robot: r.series(robot + "_dopt"))
            ax.plot(g / 60, np.where(mean > 0, mean, np.nan), color=COLORS[k % len(COLORS)], label=robot)
        if np.any([np.any(r.series(x + "_dopt") > 0) for r in rs for x in r.robots]):
            ax.set_yscale("log")
        ax.set_xlabel("time (min)")
        ax.set_ylabel("edge D-opt (mean over seeds)")
        ax.grid(alpha=0.3)
    world_method_grid(runs, worlds, methods, path, lambda rs: ": D-opt", draw)


def read_map(yaml_path):
    """(image, extent) of a map_server map written by acslam (trinary PGM)."""
    meta = {}
    with open(yaml_path) as fh:
        for line in fh:
            if ":" in line:
                k, v = line.split(":", 1)
                meta[k.strip()] = v.strip()
    img = plt.imread(os.path.join(os.path.dirname(yaml_path), meta["image"]))
    res = float(meta["resolution"])
    ox, oy = [float(x) for x in meta["origin"].strip("[]").split(",")[:2]]
    h, w = img.shape[:2]
    return img, (ox, ox + w * res, oy, oy + h * res)


def fig_goals(runs, worlds, methods, path):
    def draw(ax, rs):
        map_yaml = os.path.join(rs[0].folder, "merged_map.yaml")
        if os.path.isfile(map_yaml):
            img, extent = read_map(map_yaml)
            ax.imshow(img, cmap="gray", extent=extent, origin="upper", vmin=0, vmax=255 if img.max() > 1 else 1)
        for k, robot in enumerate(rs[0].robots):
            goals = [g for r in rs for g in r.summary.get("goals", {}).get(robot, []) if g["mode"] == "exploring"]
            ax.scatter([g["x"] for g in goals], [g["y"] for g in goals], s=8, color=COLORS[k % len(COLORS)], alpha=0.6,
                       label="%s (%d)" % (robot, len(goals)))
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    world_method_grid(runs, worlds, methods, path, lambda rs: ": goals (%d seeds)" % len(rs), draw, height=4.0)


# --- report -------------------------------------------------------------------------------

def t90(run):
    v = run.summary.get("time_to_coverage_ground_s", {}).get("90")
    return None if v is None else float(v)


def ground_ate(run):
    """The mean ATE RMSE of a run's ground robots (m)."""
    values = [run.summary["ate_rmse_m"][x] for x in run.robots if x in run.summary.get("ate_rmse_m", {})]
    return sum(values) / len(values) if values else float("nan")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out) + "\n"


def write_report(root, runs, failed, worlds, methods, out_dir, figures):
    duration = max(float(r.summary["duration_s"]) for r in runs)
    md = ["# Campaign report\n",
          "Folder `%s`: %d finished runs, %d failed; worlds %s; methods %s; %g s each.\n"
          % (root, len(runs), sum(len(v) for v in failed.values()), ", ".join(worlds), ", ".join(methods), duration),
          "Values are mean +- SD [95 % confidence interval of the mean, Student t] over seeds. Paired tests "
          "compare two methods on the seeds both finished (same world, same seed); `*` marks p < 0.05.\n"]
    md.append("## Runs\n")
    md.append(table(["world", "method", "finished", "failed", "seeds"],
                    [[w, m, len(by(runs, w, m)), len(failed.get((w, m), [])),
                      ",".join(str(r.seed) for r in sorted(by(runs, w, m), key=lambda r: r.seed))]
                     for w in worlds for m in methods]))
    md.append("## Map quality of the final merged map against the ground truth\n")
    md.append("MSE, SSIM, NCC and cosine similarity (CS) on occupancy images (see the README, Metrics).\n")
    rows = []
    for w in worlds:
        for m in methods:
            rs = by(runs, w, m)
            if rs:
                rows.append([w, m] + [fmt([r.summary["map_quality"][k] for r in rs], 3) for k in ("mse", "ssim", "ncc", "cs")])
    md.append(table(["world", "method", "MSE", "SSIM", "NCC", "CS"], rows))
    md.append("## Re-localizations per run and robot\n")
    rows = []
    for w in worlds:
        for m in methods:
            rs = by(runs, w, m)
            if not rs:
                continue
            robots = rs[0].robots
            rows.append([w, m] + [fmt([r.summary["relocalizations"].get(x, 0) for r in rs], 1) for x in robots]
                        + [fmt([sum(r.summary["relocalizations"].get(x, 0) for x in robots) for r in rs], 1)])
    nrob = max((len(r.robots) for r in runs), default=0)
    md.append(table(["world", "method"] + ["robot %d" % k for k in range(nrob)] + ["per run"], rows))
    md.append("## Trajectory error per run and agent\n")
    md.append("ATE RMSE (m) of each agent's SLAM pose against the truth over the run (`ate_rmse_m` of "
              "summary.json: the pose the agent acted on, online, no alignment); `ground` is the mean of the "
              "ground robots' in each run.\n")
    rows = []
    agents = []
    for r in runs:
        for a in r.summary.get("ate_rmse_m", {}):
            if a not in agents:
                agents.append(a)
    for w in worlds:
        for m in methods:
            rs = by(runs, w, m)
            if rs:
                rows.append([w, m] + [fmt([r.summary["ate_rmse_m"][a] for r in rs if a in r.summary["ate_rmse_m"]], 3)
                                      for a in agents] + [fmt([ground_ate(r) for r in rs], 3)])
    md.append(table(["world", "method"] + agents + ["ground"], rows))
    checkpoints = [c for c in CHECKPOINTS if c <= duration + 1e-6] or [duration]
    for col, label in (("coverage_ground_pct", "the ground robots"), ("coverage_pct", "all agents")):
        md.append("## Coverage (%%) of %s at %s\n" % (label, " / ".join("%g min" % (c / 60) for c in checkpoints)))
        rows = []
        for w in worlds:
            for m in methods:
                rs = by(runs, w, m)
                if rs:
                    rows.append([w, m] + [fmt([r.at(col, c) for r in rs], 1) for c in checkpoints])
        md.append(table(["world", "method"] + ["%g min" % (c / 60) for c in checkpoints], rows))
    md.append("## Time to 90 % ground coverage and the oracle bound\n")
    md.append("T90: when the ground robots' merged map first covered 90 % of the reachable free floor (runs that "
              "never did are counted as not reached and left out of the mean; the paired tests use the run's "
              "duration for them, a conservative censoring). T_oracle: the known-map plan of the ground team "
              "(`scripts/acslam oracle`): greedy viewpoints and a min-max tour at the speed limits; "
              "T90 / T_oracle90 compares with the oracle's time to see 90 %.\n")
    rows = []
    for w in worlds:
        o = oracle(root, w)
        o90 = o.get("t_oracle90_s") if o else None
        for m in methods:
            rs = by(runs, w, m)
            if not rs:
                continue
            ts = [t90(r) for r in rs]
            reached = [t for t in ts if t is not None]
            ratio = [t / o90 for t in reached] if o90 else []
            rows.append([w, m, "%d / %d" % (len(reached), len(rs)), fmt(reached, 0),
                         "%.0f / %.0f" % (o["t_oracle90_s"], o["t_oracle_s"]) if o else "n/a",
                         fmt(ratio, 2) if ratio else "n/a"])
    md.append(table(["world", "method", "reached 90 %", "T90 (s)", "T_oracle90 / T_oracle (s)", "T90 / T_oracle90"], rows))
    md.append("## Paired comparisons\n")
    metrics = [("coverage ground, end (%)", lambda r: r.at("coverage_ground_pct", checkpoints[-1])),
               ("T90 ground (s)", lambda r: t90(r) if t90(r) is not None else float(r.summary["duration_s"])),
               ("SSIM", lambda r: r.summary["map_quality"]["ssim"]),
               ("re-localizations per run", lambda r: sum(r.summary["relocalizations"].get(x, 0) for x in r.robots)),
               ("ATE ground (m)", ground_ate)]
    rows = []
    for w in worlds:
        for a_i, a in enumerate(methods):
            for b in methods[a_i + 1:]:
                ra, rb = by(runs, w, a), by(runs, w, b)
                if not ra or not rb:
                    continue
                for name, f in metrics:
                    n, d, pt, pw = paired({r.seed: f(r) for r in ra}, {r.seed: f(r) for r in rb})
                    rows.append([w, "%s - %s" % (a, b), name, n, "%.2f" % d if d == d else "n/a", pfmt(pt), pfmt(pw)])
    md.append(table(["world", "methods", "metric", "pairs", "mean difference", "p (paired t)", "p (Wilcoxon)"], rows))
    md.append("## Figures\n")
    for f, caption in figures:
        md.append("![%s](%s)\n\n%s\n" % (caption, f, caption))
    path = os.path.join(out_dir, "report.md")
    with open(path + ".tmp", "w") as fh:
        fh.write("\n".join(md))
    os.replace(path + ".tmp", path)


def main(argv):
    p = argparse.ArgumentParser(prog="report", description="figures and a Markdown report of a campaign folder")
    p.add_argument("dir")
    p.add_argument("--out", help="report folder (default DIR/report)")
    args = p.parse_args(argv)
    root = os.path.abspath(args.dir)
    if not os.path.isdir(root):
        fail("%s: not a folder" % args.dir)
    runs, failed, problems = discover(root)
    for msg in problems:
        print("report: warning: skipped %s" % msg, file=sys.stderr)
    if not runs:
        fail("%s holds no finished run (DIR/<world>/<method>/seed_<N>/summary.json)" % args.dir)
    worlds = sorted({r.world for r in runs})
    methods = sorted({r.method for r in runs}, key=lambda m: (["ours", "mexp", "dcm"] + [m]).index(m))
    out_dir = os.path.abspath(args.out or os.path.join(root, "report"))
    os.makedirs(out_dir, exist_ok=True)
    figures = [("coverage.png", "Coverage vs time, mean +- SD over seeds"),
               ("iou_area.png", "IoU map area vs time, mean +- SD"),
               ("frontiers.png", "Frontier points per decision cycle before and after filtering (60 s running average)"),
               ("dopt.png", "Edge D-optimality per robot over time (mean over seeds)"),
               ("goals.png", "Exploration goals of every seed over the first seed's merged map")]
    makers = [fig_coverage, fig_iou, fig_frontiers, fig_dopt, fig_goals]
    for (f, _), make in zip(figures, makers):
        make(runs, worlds, methods, os.path.join(out_dir, f))
    write_report(root, runs, failed, worlds, methods, out_dir, figures)
    print("report: %d runs (%s x %s) -> %s (report.md, %s)"
          % (len(runs), ",".join(worlds), ",".join(methods), out_dir, ", ".join(f for f, _ in figures)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
