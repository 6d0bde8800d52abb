#!/usr/bin/python3
"""Soak test: experiments on procedurally generated worlds with every preset, checked for
crashes, hangs, NaNs, stuck robots and low coverage.

usage: scripts/soak.py [--runs N] [--duration S] [-j N] [--methods M,...] [--timeout S] [--out DIR]

Run k (0-based) uses the generated world random_<w> (w = k // len(methods) + 1, written by
`acslam_sim_cli gen-world --seed w`, see sim_ode/include/acslam/sim/world_generator.h), method
methods[k % len(methods)] and seed w, for --duration s of sim time (default 300). Findings:
  crash         the run exited non-zero (a signal, an exception, a sanitizer report)
  hang          the run took more than --timeout s of wall time (killed)
  nan           "nan" or "inf" in its summary.json or timeseries.csv
  stuck         a ground robot had a goal (exploring or re-localizing) at every sample of a
                window of more than 60 s of sim time and its true position moved less than
                0.15 m from the window's start
  low_coverage  the ground robots' merged map ends below 80 % of the reachable free floor (the
                floor is all reachable, so reachable unknown space is left)
Writes DIR/soak.json (every run and its findings); the last line is BENCH {json} with the
counts. Exit 0 when every count is zero, 1 otherwise, 2 for bad input.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import campaign  # noqa: E402

STUCK_WINDOW_S = 60.0
STUCK_MOVE_M = 0.15
LOW_COVERAGE_PCT = 80.0
NAN = re.compile(r"(?<![A-Za-z_])(nan|-?inf)(?![A-Za-z_])", re.IGNORECASE)


def stuck_robots(run_dir):
    """Robots that held a goal for more than STUCK_WINDOW_S without moving (true position)."""
    import csv
    with open(os.path.join(run_dir, "timeseries.csv")) as fh:
        rows = list(csv.DictReader(fh))
    robots = [c[: -len("_true_x")] for c in (rows[0].keys() if rows else []) if c.endswith("_true_x")]
    found = []
    for r in robots:
        start = None  # index where the current goal-holding stretch began
        for k, row in enumerate(rows):
            if row[r + "_mode"] not in ("exploring", "relocalizing"):
                start = None
                continue
            if start is None:
                start = k
            x0, y0 = float(rows[start][r + "_true_x"]), float(rows[start][r + "_true_y"])
            if ((float(row[r + "_true_x"]) - x0) ** 2 + (float(row[r + "_true_y"]) - y0) ** 2) ** 0.5 >= STUCK_MOVE_M:
                start = k
                continue
            if float(row["t"]) - float(rows[start]["t"]) > STUCK_WINDOW_S:
                found.append("%s at t = %s s" % (r, rows[start]["t"]))
                break
    return found


def check(run_dir):
    """Findings of a finished run: {kind: detail}."""
    findings = {}
    for f in ("summary.json", "timeseries.csv"):
        with open(os.path.join(run_dir, f)) as fh:
            m = NAN.search(fh.read())
        if m:
            findings["nan"] = "%s holds '%s'" % (f, m.group(0))
    stuck = stuck_robots(run_dir)
    if stuck:
        findings["stuck"] = "; ".join(stuck)
    with open(os.path.join(run_dir, "summary.json")) as fh:
        text = fh.read()
    try:
        cov = float(json.loads(text)["coverage_ground_pct"])
    except (ValueError, KeyError):  # C++ streams write NaN as nan, which is not JSON
        m = re.search(r'"coverage_ground_pct":\s*([-+0-9.eE]+)', text)
        cov = float(m.group(1)) if m else float("nan")
        findings.setdefault("nan", "summary.json is not valid JSON")
    if not cov >= LOW_COVERAGE_PCT:
        findings["low_coverage"] = "ground coverage %.1f %%" % cov
    return findings, cov


def main(argv):
    p = argparse.ArgumentParser(prog="soak", description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--duration", type=float, default=300.0)
    p.add_argument("-j", "--jobs", type=int, default=2)
    p.add_argument("--methods", default="ours,mexp,dcm")
    p.add_argument("--timeout", type=float, default=600.0, help="wall seconds before a run counts as hung")
    p.add_argument("--out", default=os.path.join(campaign.ROOT, "results", "soak"))
    args = p.parse_args(argv)
    try:
        if args.runs < 1 or args.jobs < 1 or not args.duration > 0 or not args.timeout > 0:
            raise campaign.InputError("--runs, -j, --duration and --timeout must be positive")
        methods = [campaign.resolve("method", m) for m in args.methods.split(",") if m]
        if not methods:
            raise campaign.InputError("--methods is empty")
        exe = campaign.experiment_binary()
    except campaign.InputError as e:
        campaign.fail(str(e))
    out = os.path.abspath(args.out)
    sim_cli = os.environ.get("ACSLAM_SIM_CLI") or os.path.join(os.path.dirname(exe), "acslam_sim_cli")
    worlds_dir = os.path.join(out, "worlds")
    os.makedirs(worlds_dir, exist_ok=True)
    runs = []
    for k in range(args.runs):
        w = k // len(methods) + 1
        world = os.path.join(worlds_dir, "random_%d.yaml" % w)
        if not os.path.isfile(world):
            r = subprocess.run([sim_cli, "gen-world", "--seed", str(w), "--out", world], capture_output=True, text=True)
            if r.returncode != 0:
                campaign.fail("gen-world --seed %d: %s" % (w, (r.stderr or r.stdout).strip()), 1)
        mk, ma = methods[k % len(methods)]
        runs.append(campaign.Run("random_%d" % w, world, mk, ma, w, args.duration, os.path.join(out, "runs")))
    for r in runs:  # a soak always runs afresh
        campaign.shutil.rmtree(r.final, ignore_errors=True)
        campaign.shutil.rmtree(r.failed, ignore_errors=True)
        campaign.clean_stale(r.parent)  # temporary folders of an interrupted soak
    counts = {"crashes": 0, "hangs": 0, "nans": 0, "stuck": 0, "low_coverage": 0}
    records = []
    progress = campaign.Progress(len(runs), 0, args.jobs)
    queue, active = list(runs), []
    t0 = time.time()
    print("soak: %d runs on %d generated worlds x %s, %g s each, -j %d, into %s"
          % (len(runs), len({r.world for r in runs}), ",".join(m for m, _ in methods), args.duration, args.jobs, out),
          file=sys.stderr)
    try:
        while queue or active:
            while queue and len(active) < args.jobs:
                active.append(campaign.start(queue.pop(0), exe))
            time.sleep(0.2)
            for s in list(active):
                code = s.proc.poll()
                hung = code is None and time.time() - s.t0 > args.timeout
                if code is None and not hung:
                    continue
                if hung:
                    s.proc.kill()
                    code = s.proc.wait()
                active.remove(s)
                err = campaign.finish(s, code)
                rec = {"run": s.run.name, "world": s.run.world_arg, "method": s.run.method, "seed": s.run.seed,
                       "exit": code, "wall_s": round(time.time() - s.t0, 1), "findings": {}}
                if hung:
                    rec["findings"]["hang"] = "killed after %.0f s of wall time" % args.timeout
                    counts["hangs"] += 1
                elif err:
                    rec["findings"]["crash"] = err
                    counts["crashes"] += 1
                else:
                    findings, cov = check(s.run.final)
                    rec["findings"] = findings
                    rec["coverage_ground_pct"] = cov
                    for kind, key in (("nan", "nans"), ("stuck", "stuck"), ("low_coverage", "low_coverage")):
                        counts[key] += kind in findings
                records.append(rec)
                progress.done += 1
                progress.walls.append(rec["wall_s"])
                progress.failed += bool(rec["findings"])
                detail = "; ".join("%s: %s" % kv for kv in rec["findings"].items()) or "ok"
                print("soak: %s (%s): %s" % (s.run.name, os.path.basename(s.run.world_arg), detail), file=sys.stderr)
                progress.show([a.run.name for a in active])
    except KeyboardInterrupt:
        for s in active:
            s.proc.terminate()
        campaign.fail("interrupted", 130)
    with open(os.path.join(out, "soak.json.tmp"), "w") as fh:
        json.dump({"runs": records, "counts": counts, "duration_s": args.duration}, fh, indent=2)
    os.replace(os.path.join(out, "soak.json.tmp"), os.path.join(out, "soak.json"))
    bench = dict(runs=len(records), **counts, wall_s=round(time.time() - t0, 1))
    print("BENCH " + json.dumps(bench))
    return 0 if not any(counts.values()) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
