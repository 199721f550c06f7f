#!/usr/bin/env python3
"""Checks the pouring sample's targets on the output folder of run.sh (docs/results.md, "Pouring").

usage: check_targets.py OUT          exits 1, naming each target missed

Asserted (the paper's claims as numbers): diagonal W passes every task check on the 7
demonstrated set-ups and on the swapped one; its runs have no pause at a hand-over between arm
skills on at least 5 of the 7 demonstrated set-ups while the manual sequence pauses at every
hand-over of the arm; diagonal W's mean squared jerk is at least 5x lower than the manual
sequence's on every set-up; the manual sequence misses the pour duration. Full W is reported
only (docs/results.md says why).
"""
import json
import sys

TASK = ["hand_open_at_grasp", "hand_closed_at_grasp", "pour_tilt_seconds", "bottle_returned",
        "rest_position", "rest_orientation_deg"]
DEMOS = [f"demo_{k}" for k in range(7)]
SETUPS = DEMOS + ["swapped"] + [f"new_{k}" for k in range(5)]


def main():
    out = sys.argv[1]
    m = lambda mode, s: json.load(open(f"{out}/{mode}/{s}/metrics.json"))["checks"]
    missed = []
    for s in DEMOS + ["swapped"]:
        failed = [c for c in TASK if not m("diagonal", s)[c]["pass"]]
        if failed:
            missed.append(f"diagonal W on {s}: {', '.join(failed)} failed")
    smooth = sum(m("diagonal", s)["velocity_dips"]["value"] == 0 for s in DEMOS)
    if smooth < 5:
        missed.append(f"diagonal W pauses at a hand-over on {7 - smooth} of 7 demonstrated set-ups")
    for s in SETUPS:
        manual, blended = m("manual", s), m("diagonal", s)
        if manual["velocity_dips"]["value"] < 3:
            missed.append(f"manual sequence on {s}: {manual['velocity_dips']['value']} pauses (< 3)")
        ratio = manual["mean_squared_jerk"]["value"] / blended["mean_squared_jerk"]["value"]
        if ratio < 5:
            missed.append(f"{s}: mean squared jerk only {ratio:.1f}x lower than the manual sequence")
        if manual["pour_tilt_seconds"]["pass"]:
            missed.append(f"manual sequence on {s}: the pour duration is right (expected wrong)")
    for line in missed:
        print("missed:", line)
    print(f"{len(missed)} target(s) missed" if missed else "all asserted targets met")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
