#!/usr/bin/python3
"""Summarise catkin test results (gtest and rostest XML) and exit non-zero on any failure.

usage: test_summary.py RESULTS_DIR RUN_TESTS_LOG RUN_TESTS_EXIT_CODE
The last line printed is always "N passed, N failed".
"""
import os
import sys
import xml.etree.ElementTree as ET


def main():
    results_dir, log_path, rc = sys.argv[1], sys.argv[2], int(sys.argv[3])
    passed, failed, lines, failures = 0, 0, [], []
    files = []
    for root, _, names in os.walk(results_dir):
        files += [os.path.join(root, n) for n in names if n.endswith(".xml")]
    for path in sorted(files):
        name = os.path.basename(path)
        # rostest writes a summary file per launch file and the test node's own gtest file;
        # count the test node's cases once (from the rostest-*.xml, which holds them all).
        if name.startswith("rosunit-"):
            continue
        try:
            tree = ET.parse(path)
        except ET.ParseError as e:
            failed += 1
            failures.append(f"{name}: unreadable result file ({e})")
            continue
        p = f = 0
        for case in tree.iter("testcase"):
            bad = case.find("failure") is not None or case.find("error") is not None
            if case.find("skipped") is not None:
                continue
            if bad:
                f += 1
                el = case.find("failure") if case.find("failure") is not None else case.find("error")
                msg = (el.get("message") or el.text or "").strip().splitlines()
                failures.append(f"{case.get('classname', '')}.{case.get('name', '')}: {msg[0] if msg else ''}")
            else:
                p += 1
        if p + f == 0:
            # a suite that ran nothing (crashed test binary, rostest that never connected)
            f = 1
            failures.append(f"{name}: no test case ran")
        passed += p
        failed += f
        lines.append(f"  {'FAIL' if f else 'ok  '} {name}: {p} passed, {f} failed")
    print("test results:")
    print("\n".join(lines) if lines else "  (no result files)")
    if failures:
        print("failures:")
        for x in failures:
            print("  " + x)
    if rc != 0 and not failures:
        print(f"run_tests exited with {rc}; see {log_path}")
        failed += 1
    if passed + failed == 0:
        print(f"no test ran; see {log_path}")
    print(f"{passed} passed, {failed} failed")
    sys.exit(0 if failed == 0 and passed > 0 else 1)


if __name__ == "__main__":
    main()
