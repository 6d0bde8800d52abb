#!/usr/bin/env python3
"""Short-range accuracy of the SLAM and of the odometry, from bench slam's trajectories.csv.

For every agent the frames are cut into windows of --window frames (5 = 1 s at 5 Hz). For each
window whose frames the twin without loop closure tracked OK (no_lc_state), the motion from its first to its last frame is taken in
the first frame's base frame, for the SLAM without loop closure (no_lc_*, so that no closure
jumps inside a window), for the odometry (odom_*) and for the truth (true_*). The script prints
the mean translation error (m) and rotation error (rad) of the SLAM's and the odometry's window
motions against the truth.

    scripts/acslam bench slam --out DIR
    scripts/slam_windows.py DIR/trajectories.csv
"""
import csv
import math
import sys


def relative(a, b):
    """b in a's frame: (dx, dy, dyaw)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    return c * dx + s * dy, -s * dx + c * dy, math.remainder(b[2] - a[2], 2 * math.pi)


def errors(est, truth):
    return math.hypot(est[0] - truth[0], est[1] - truth[1]), abs(math.remainder(est[2] - truth[2], 2 * math.pi))


def main(argv):
    window = 5
    args = list(argv)
    if "--window" in args:
        i = args.index("--window")
        try:
            window = int(args[i + 1])
        except (IndexError, ValueError):
            sys.exit("slam_windows.py: --window needs a whole number of frames")
        if window < 1:
            sys.exit(f"slam_windows.py: --window {window} must be >= 1")
        del args[i:i + 2]
    if len(args) != 1:
        sys.exit("usage: slam_windows.py TRAJECTORIES.csv [--window FRAMES]")
    path = args[0]
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"slam_windows.py: {path}: {e.strerror}")
    need = ["agent", "no_lc_state", "no_lc_x", "no_lc_y", "no_lc_yaw", "true_x", "true_y", "true_yaw", "odom_x", "odom_y", "odom_yaw"]
    if not rows or any(k not in rows[0] for k in need):
        sys.exit(f"slam_windows.py: {path}: not a bench slam trajectories.csv (columns {', '.join(need)})")
    agents = {}
    for r in rows:
        agents.setdefault(r["agent"], []).append(r)
    print(f"windows of {window} frames tracked OK throughout; mean error of the window's motion")
    print(f"{'agent':10} {'windows':>7} {'slam m':>8} {'slam rad':>9} {'odom m':>8} {'odom rad':>9} {'path m':>7}")
    for name, rs in agents.items():
        pose = lambda r, p: (float(r[p + "_x"]), float(r[p + "_y"]), float(r[p + "_yaw"]))
        n, st, sr, ot, orr, dist = 0, 0.0, 0.0, 0.0, 0.0, 0.0
        for i in range(0, len(rs) - window, window):
            j = i + window
            if any(rs[k]["no_lc_state"] != "ok" for k in range(i, j + 1)):
                continue
            truth = relative(pose(rs[i], "true"), pose(rs[j], "true"))
            e = errors(relative(pose(rs[i], "no_lc"), pose(rs[j], "no_lc")), truth)
            o = errors(relative(pose(rs[i], "odom"), pose(rs[j], "odom")), truth)
            n += 1
            st, sr, ot, orr = st + e[0], sr + e[1], ot + o[0], orr + o[1]
            dist += math.hypot(truth[0], truth[1])
        if n == 0:
            print(f"{name:10} {0:7d}")
            continue
        print(f"{name:10} {n:7d} {st / n:8.4f} {sr / n:9.4f} {ot / n:8.4f} {orr / n:9.4f} {dist / n:7.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
