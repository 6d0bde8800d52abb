#!/usr/bin/python3
"""Experiment campaigns: every world x method x seed as its own acslam_experiment process.

usage:
  scripts/campaign.py run --worlds W[,W...] --methods M[,M...] [--seeds N | --seed-list S,S...]
                          [--duration S] [-j N] --out DIR [--slurm FILE] [--no-oracle]
  scripts/campaign.py one --world W --method M --seed S --duration S --out DIR

Worlds and methods are names (worlds/NAME.yaml, config/methods/NAME.yaml) or YAML paths. The
runs land in DIR/<world>/<method>/seed_<N>/ (summary.json, timeseries.csv, goals.csv, map.png,
merged_map.{yaml,pgm}, log.txt). A run is written into a hidden temporary folder and renamed
when it has finished, so a folder seed_<N> always holds a finished run; a second call skips
the finished runs and redoes the rest (resume). A failed run is recorded in
DIR/<world>/<method>/seed_<N>.failed/ (error.txt, log.txt) and does not stop the others; it is
retried on the next call. Exit code: 0 when every run succeeded, 1 when one failed, 2 for bad
input, 130 when interrupted. `one` runs a single combination the same way (the Slurm array
tasks call it). --slurm FILE writes a job-array script instead of running. The runs of one
world and seed share the UAVs' offline survey through DIR/uav_surveys/ (acslam_experiment
--uav-survey-dir): the first flies it, the others read it, with the same results.

Needs the package environment (source .build/devel/setup.bash; `scripts/acslam campaign` does it).
The binaries are taken from $ACSLAM_WS (default .build) unless $ACSLAM_EXPERIMENT / $ACSLAM_SIM_CLI
name them.
"""
import argparse
import ctypes
import errno
import fcntl
import json
import os
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARTIAL_PREFIX = ".partial."


class InputError(Exception):
    pass


def fail(msg, code=2):
    print("campaign: error: " + msg, file=sys.stderr)
    sys.exit(code)


def experiment_binary():
    ws = os.environ.get("ACSLAM_WS", os.path.join(ROOT, ".build"))
    exe = os.environ.get("ACSLAM_EXPERIMENT") or os.path.join(ws, "devel", "lib", "acslam", "acslam_experiment")
    if not os.access(exe, os.X_OK):
        raise InputError("%s not found: build first (scripts/acslam build)" % exe)
    if "acslam" not in os.environ.get("ROS_PACKAGE_PATH", "") and not os.environ.get("CMAKE_PREFIX_PATH"):
        raise InputError("the package environment is not set: source %s/devel/setup.bash "
                         "(or use scripts/acslam campaign)" % ws)
    return exe


def resolve(kind, value):
    """(key, argument) of a world or a method given by name or path."""
    if value.endswith(".yaml") or os.sep in value:
        path = os.path.abspath(value)
        if not os.path.isfile(path):
            raise InputError("--%ss: file '%s' not found" % (kind, value))
        return os.path.splitext(os.path.basename(path))[0], path
    folder = os.path.join(ROOT, "worlds" if kind == "world" else os.path.join("config", "methods"))
    path = os.path.join(folder, value + ".yaml")
    if not os.path.isfile(path):
        names = sorted(f[:-5] for f in os.listdir(folder) if f.endswith(".yaml"))
        raise InputError("--%ss: unknown %s '%s' (known: %s, or a YAML path)" % (kind, kind, value, ", ".join(names)))
    return value, (path if kind == "world" else value)


SURVEY_DIR = "uav_surveys"


class Run:
    def __init__(self, world, world_arg, method, method_arg, seed, duration, out):
        self.world, self.world_arg = world, world_arg
        self.method, self.method_arg = method, method_arg
        self.seed, self.duration = seed, duration
        self.parent = os.path.join(out, world, method)
        self.final = os.path.join(self.parent, "seed_%d" % seed)
        self.failed = self.final + ".failed"
        # the UAVs' offline surveys, flown by the first run of a world and seed and read by the
        # others (the paper's offline drone maps, the same for every method)
        self.surveys = os.path.join(out, SURVEY_DIR)

    @property
    def name(self):
        return "%s/%s/%d" % (self.world, self.method, self.seed)

    def finished(self):
        summary = os.path.join(self.final, "summary.json")
        if not os.path.isfile(summary):
            return False
        try:
            with open(summary) as fh:
                d = json.load(fh)
        except (OSError, ValueError):
            return False
        if abs(float(d.get("duration_s", -1)) - self.duration) > 1e-6:
            raise InputError("%s holds a run of %g s, this campaign asks for %g s: use another --out"
                             % (self.final, float(d.get("duration_s", -1)), self.duration))
        return True

    def command(self, exe, out):
        return [exe, "--world", self.world_arg, "--method", self.method_arg, "--seed", str(self.seed),
                "--duration", repr(self.duration), "--out", out, "--uav-survey-dir", self.surveys]


def die_with_parent():
    """Child processes get SIGTERM when the campaign dies, even by SIGKILL (Linux)."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def pid_alive(pid):
    try:
        os.kill(pid, 0)
    except OSError as e:
        return e.errno == errno.EPERM
    try:  # a killed process not yet reaped by its parent is a zombie: gone
        with open("/proc/%d/stat" % pid) as fh:
            return fh.read().rsplit(")", 1)[-1].split()[0] != "Z"
    except OSError:
        return True


def partial_name(seed):
    """A run's temporary folder: .partial.seed_<N>.<host>.<pid> (unique across the hosts of a cluster)."""
    return "%sseed_%d.%s.%d" % (PARTIAL_PREFIX, seed, socket.gethostname().replace(".", "_"), os.getpid())


def clean_stale(parent):
    """Removes this host's temporary folders whose process is gone (a killed campaign)."""
    if not os.path.isdir(parent):
        return
    host = socket.gethostname().replace(".", "_")
    for f in os.listdir(parent):
        if not f.startswith(PARTIAL_PREFIX):
            continue
        parts = f.rsplit(".", 2)
        try:
            mine, pid = parts[-2] == host, int(parts[-1])
        except (IndexError, ValueError):
            mine, pid = True, -1
        if mine and not pid_alive(pid):
            shutil.rmtree(os.path.join(parent, f), ignore_errors=True)


class Started:
    def __init__(self, run, proc, tmp, log, t0):
        self.run, self.proc, self.tmp, self.log, self.t0 = run, proc, tmp, log, t0


def start(run, exe):
    os.makedirs(run.parent, exist_ok=True)
    tmp = os.path.join(run.parent, partial_name(run.seed))
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    log = open(os.path.join(tmp, "log.txt"), "w")
    proc = subprocess.Popen(run.command(exe, tmp), stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True, preexec_fn=die_with_parent)  # Ctrl-C reaches the campaign only
    return Started(run, proc, tmp, log, time.time())


def machine_probe(exe, duration):
    """Wall seconds of a fixed reference run (house, ours, seed 1, `duration` s of sim time), alone:
    its work is the same every time, so its wall time measures the machine's speed of the moment."""
    world = resolve("world", "house")[1]
    tmp = tempfile.mkdtemp(prefix="acslam_probe.")
    try:
        t0 = time.time()
        r = subprocess.run([exe, "--world", world, "--method", "ours", "--seed", "1", "--duration", repr(duration),
                            "--out", os.path.join(tmp, "run")], capture_output=True, text=True)
        wall = time.time() - t0
        if r.returncode != 0:
            raise InputError("the machine probe (%s, --probe-duration %g) failed with exit code %d: %s"
                             % (exe, duration, r.returncode, (r.stderr or r.stdout).strip().splitlines()[-1:]))
        return round(wall, 2)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def last_error(log_path):
    try:
        with open(log_path) as fh:
            lines = [l.strip() for l in fh if l.strip()]
    except OSError:
        return "no log"
    errs = [l for l in lines if "error" in l.lower()]
    return (errs or lines or ["no output"])[-1]


def finish(s, code):
    """Moves a run's temporary folder to its final place (or to .failed); returns an error or None."""
    s.log.close()
    run = s.run
    if code == 0 and os.path.isfile(os.path.join(s.tmp, "summary.json")):
        shutil.rmtree(run.final, ignore_errors=True)
        os.rename(s.tmp, run.final)  # atomic: seed_N appears complete or not at all
        shutil.rmtree(run.failed, ignore_errors=True)
        return None
    why = last_error(os.path.join(s.tmp, "log.txt"))
    if code == 0:
        why = "exit 0 but no summary.json"
    shutil.rmtree(run.failed, ignore_errors=True)
    os.rename(s.tmp, run.failed)
    with open(os.path.join(run.failed, "error.txt"), "w") as fh:
        fh.write("exit %d: %s\n%s\n" % (code, why, " ".join(shlex.quote(a) for a in run.command("acslam_experiment", "OUT"))))
    return "exit %d: %s" % (code, why)


def fmt_time(s):
    s = int(round(s))
    return "%dh%02dm%02ds" % (s // 3600, s % 3600 // 60, s % 60) if s >= 3600 else "%dm%02ds" % (s // 60, s % 60)


class Progress:
    def __init__(self, total, skipped, jobs):
        self.total, self.done, self.failed, self.jobs = total, skipped, 0, jobs
        self.skipped = skipped
        self.t0 = time.time()
        self.walls = []
        self.tty = sys.stderr.isatty()

    def line(self, running):
        elapsed = time.time() - self.t0
        todo = self.total - self.done
        if self.walls:
            eta = "ETA " + fmt_time(sum(self.walls) / len(self.walls) * todo / self.jobs)
        else:
            eta = "ETA -"
        width = 30
        filled = int(width * self.done / max(1, self.total))
        bar = "#" * filled + "-" * (width - filled)
        return "[%s] %d/%d runs, %d failed, elapsed %s, %s%s" % (
            bar, self.done, self.total, self.failed, fmt_time(elapsed), eta,
            (" | running " + ", ".join(running)) if running else "")

    def show(self, running, final=False):
        text = self.line(running)
        if self.tty and not final:
            sys.stderr.write("\r\033[K" + text[:shutil.get_terminal_size((120, 20)).columns - 1])
        else:
            sys.stderr.write(("\r\033[K" if self.tty else "") + text + "\n")
        sys.stderr.flush()


def write_manifest(out, args, runs):
    manifest = {"worlds": args.worlds, "methods": args.methods, "seeds": sorted({r.seed for r in runs}),
                "duration_s": args.duration, "runs": len(runs)}
    tmp = os.path.join(out, "campaign.json.tmp")
    with open(tmp, "w") as fh:
        json.dump(manifest, fh, indent=2)
    os.replace(tmp, os.path.join(out, "campaign.json"))


def oracle_for_worlds(worlds, out):
    """DIR/<world>/oracle.json: the known-map bound of each world (once; skipped when present)."""
    ws = os.environ.get("ACSLAM_WS", os.path.join(ROOT, ".build"))
    exe = os.environ.get("ACSLAM_SIM_CLI") or os.path.join(ws, "devel", "lib", "acslam", "acslam_sim_cli")
    for key, path in worlds:
        dest = os.path.join(out, key, "oracle.json")
        if os.path.isfile(dest):
            continue
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        r = subprocess.run([exe, "oracle", path, "--out", os.path.join(out, key, "oracle")], capture_output=True, text=True)
        if r.returncode != 0:
            print("campaign: warning: oracle of %s failed: %s" % (key, (r.stderr or r.stdout).strip()), file=sys.stderr)
            continue
        line = [l for l in r.stdout.splitlines() if l.startswith("{")]
        if line:
            with open(dest + ".tmp", "w") as fh:
                fh.write(line[-1] + "\n")
            os.replace(dest + ".tmp", dest)


def build_runs(args):
    worlds = [resolve("world", w) for w in args.worlds.split(",") if w]
    methods = [resolve("method", m) for m in args.methods.split(",") if m]
    if not worlds:
        raise InputError("--worlds is empty")
    if not methods:
        raise InputError("--methods is empty")
    if args.seed_list:
        try:
            seeds = [int(s) for s in args.seed_list.split(",") if s]
        except ValueError:
            raise InputError("--seed-list '%s' is not a list of integers" % args.seed_list)
    else:
        if args.seeds < 1:
            raise InputError("--seeds %d must be >= 1" % args.seeds)
        seeds = list(range(1, args.seeds + 1))
    if not args.duration > 0:
        raise InputError("--duration %g must be > 0" % args.duration)
    out = os.path.abspath(args.out)
    # seed by seed, so that an interrupted campaign has whole seeds of every world and method;
    # within a seed the worlds alternate, so that runs started together fly different UAV
    # surveys and the later ones of each world read them
    runs = [Run(wk, wa, mk, ma, s, args.duration, out) for s in seeds for mk, ma in methods for wk, wa in worlds]
    return worlds, runs, out


def write_slurm(path, runs, out, args):
    lines = ["#!/bin/bash",
             "# acslam campaign as a Slurm job array: one run per task. Safe to resubmit: a task",
             "# whose run folder holds summary.json exits at once. Submit: sbatch %s" % os.path.basename(path),
             "#SBATCH --job-name=acslam-campaign",
             "#SBATCH --array=0-%d" % (len(runs) - 1),
             "#SBATCH --cpus-per-task=1",
             "#SBATCH --mem=2G",
             "#SBATCH --time=%d" % max(10, int(args.duration / 60.0 * 2) + 10),
             "#SBATCH --output=%s/slurm-%%A_%%a.log" % out,
             "set -euo pipefail",
             "ACSLAM_ROOT=%s" % shlex.quote(ROOT),
             "WS=${ACSLAM_WS:-$ACSLAM_ROOT/.build}",
             "set +u; source \"$WS/devel/setup.bash\"; set -u",
             "RUNS=("]
    for r in runs:
        lines.append("  %s" % shlex.quote(" ".join(shlex.quote(a) for a in [
            "--world", r.world_arg, "--method", r.method_arg, "--seed", str(r.seed), "--duration", repr(r.duration),
            "--out", out])))
    lines += [")",
              "TASK=${SLURM_ARRAY_TASK_ID:?run me with sbatch, or set SLURM_ARRAY_TASK_ID}",
              "eval \"set -- ${RUNS[$TASK]}\"",
              "exec /usr/bin/python3 \"$ACSLAM_ROOT/scripts/campaign.py\" one \"$@\"",
              ""]
    tmp = path + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("\n".join(lines))
    os.chmod(tmp, 0o755)
    os.replace(tmp, path)


def lock(out):
    os.makedirs(out, exist_ok=True)
    fh = open(os.path.join(out, ".lock"), "w")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise InputError("%s is in use by another campaign (lock %s/.lock)" % (out, out))
    return fh


def cmd_run(args):
    worlds, runs, out = build_runs(args)
    if args.jobs < 1:
        raise InputError("-j %d must be >= 1" % args.jobs)
    if not args.probe_duration >= 0:
        raise InputError("--probe-duration %g must be >= 0 (s of sim time; 0 = no probe)" % args.probe_duration)
    if args.slurm:
        os.makedirs(out, exist_ok=True)
        write_slurm(os.path.abspath(args.slurm), runs, out, args)
        print("campaign: wrote %s: %d array tasks into %s (sbatch %s)" % (args.slurm, len(runs), out, args.slurm))
        return 0
    exe = experiment_binary()
    held = lock(out)
    if not os.access(out, os.W_OK):
        raise InputError("--out '%s' is not writable" % out)
    st = os.statvfs(out)
    if st.f_bavail * st.f_frsize < len(runs) * (5 << 20):
        raise InputError("--out '%s': %d MB free, the campaign needs about %d MB"
                         % (out, st.f_bavail * st.f_frsize >> 20, len(runs) * 5))
    for p in {r.parent for r in runs}:
        clean_stale(p)
    todo = [r for r in runs if not r.finished()]
    write_manifest(out, args, runs)
    if not args.no_oracle:
        oracle_for_worlds(worlds, out)
    probe = []
    if args.probe_duration > 0:
        probe.append(machine_probe(exe, args.probe_duration))
        print("campaign: machine probe before (house, ours, seed 1, %g s alone): %.2f s wall" % (args.probe_duration, probe[0]),
              file=sys.stderr)
    progress = Progress(len(runs), len(runs) - len(todo), args.jobs)
    print("campaign: %d runs (%d worlds x %d methods x %d seeds, %g s each), %d finished already, %d to run, -j %d, into %s"
          % (len(runs), len(worlds), len({r.method for r in runs}), len({r.seed for r in runs}), args.duration,
             len(runs) - len(todo), len(todo), args.jobs, out), file=sys.stderr)
    active = []
    failures = []
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signum)

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    queue = list(todo)
    last_show = 0.0
    try:
        while (queue or active) and not interrupted:
            while queue and len(active) < args.jobs and not interrupted:
                active.append(start(queue.pop(0), exe))
            time.sleep(0.2)
            if interrupted:
                break
            for s in list(active):
                code = s.proc.poll()
                if code is None:
                    continue
                active.remove(s)
                err = finish(s, code)
                progress.done += 1
                progress.walls.append(time.time() - s.t0)
                if err:
                    progress.failed += 1
                    failures.append((s.run, err))
                    if progress.tty:
                        sys.stderr.write("\r\033[K")
                    print("campaign: %s failed: %s (%s)" % (s.run.name, err, s.run.failed), file=sys.stderr)
                if not progress.tty:
                    progress.show([a.run.name for a in active])
            if progress.tty and time.time() - last_show > 0.5:
                progress.show([a.run.name for a in active])
                last_show = time.time()
    finally:
        for s in active:  # interrupted: stop the running ones; their temporary folders go
            s.proc.terminate()
        for s in active:
            try:
                s.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                s.proc.kill()
                s.proc.wait()
            s.log.close()
            shutil.rmtree(s.tmp, ignore_errors=True)
        held.close()
    if progress.tty:
        progress.show([], final=True)
    if interrupted:
        print("campaign: interrupted: %d of %d runs finished and kept; run the same command again to resume"
              % (progress.done - progress.failed, len(runs)), file=sys.stderr)
        return 130
    ok = len(runs) - len(failures)
    wall = time.time() - progress.t0
    print("campaign: %d of %d runs finished, %d failed, wall %s; results in %s"
          % (ok, len(runs), len(failures), fmt_time(wall), out), file=sys.stderr)
    for r, err in failures:
        print("  failed: %s: %s" % (r.name, err), file=sys.stderr)
    if args.probe_duration > 0:
        probe.append(machine_probe(exe, args.probe_duration))
        print("campaign: machine probe after: %.2f s wall (before: %.2f s)" % (probe[1], probe[0]), file=sys.stderr)
    if args.bench:
        bench = {"wall_s": round(wall, 1), "runs": len(todo), "failed": len(failures),
                 "sim_hours": round(len(todo) * args.duration / 3600.0, 3), "jobs": args.jobs}
        if probe:
            bench["probe_s"] = probe
        print("BENCH " + json.dumps(bench))
    return 1 if failures else 0


def cmd_one(args):
    (wk, wa), (mk, ma) = resolve("world", args.world), resolve("method", args.method)
    if not args.duration > 0:
        raise InputError("--duration %g must be > 0" % args.duration)
    run = Run(wk, wa, mk, ma, args.seed, args.duration, os.path.abspath(args.out))
    if run.finished():
        print("campaign: %s finished already (%s)" % (run.name, run.final))
        return 0
    clean_stale(run.parent)
    s = start(run, experiment_binary())
    err = finish(s, s.proc.wait())
    if err:
        print("campaign: %s failed: %s (%s)" % (run.name, err, run.failed), file=sys.stderr)
        return 1
    print("campaign: %s finished (%s)" % (run.name, run.final))
    return 0


def main(argv):
    p = argparse.ArgumentParser(prog="campaign", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="every world x method x seed")
    r.add_argument("--worlds", required=True)
    r.add_argument("--methods", required=True)
    r.add_argument("--seeds", type=int, default=10, help="seeds 1..N (default 10)")
    r.add_argument("--seed-list", help="explicit seeds, e.g. 3,7")
    r.add_argument("--duration", type=float, default=900.0)
    r.add_argument("-j", "--jobs", type=int, default=2)
    r.add_argument("--out", required=True)
    r.add_argument("--slurm", help="write a Slurm job-array script to this file instead of running")
    r.add_argument("--no-oracle", action="store_true", help="skip the oracle bound of each world")
    r.add_argument("--bench", action="store_true", help="end with BENCH {json}: wall_s, runs (run by this call), failed, sim_hours")
    r.add_argument("--probe-duration", type=float, default=0.0,
                   help="before the first run and after the last, time a fixed reference run (house, ours, seed 1, "
                        "this many s of sim time) alone; BENCH gets probe_s [before, after] (default 0: no probe)")
    o = sub.add_parser("one", help="a single run (used by the Slurm array tasks)")
    o.add_argument("--world", required=True)
    o.add_argument("--method", required=True)
    o.add_argument("--seed", type=int, required=True)
    o.add_argument("--duration", type=float, default=900.0)
    o.add_argument("--out", required=True)
    args = p.parse_args(argv)
    try:
        return cmd_run(args) if args.cmd == "run" else cmd_one(args)
    except InputError as e:
        fail(str(e))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
