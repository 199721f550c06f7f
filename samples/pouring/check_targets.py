#!/usr/bin/env python3
"""Checks the pouring sample's targets on the output folder of run.sh (docs/results.md, "Pouring").

usage: check_targets.py OUT [task|smooth]   exits 1, naming each target missed (default: both)

Asserted (the paper's claims as numbers): diagonal and full W pass every task check on the 7
demonstrated set-ups and diagonal W on the swapped one; the diagonal runs have no pause at a
hand-over between arm skills on at least 5 of the 7 demonstrated set-ups while the manual sequence
pauses at every hand-over of the arm; the mean squared jerk of both is at least 5x lower than the
manual sequence's on every set-up; the manual sequence misses the pour duration. The full model's
other results (swapped and new set-ups, pauses) are reported only: they depend on the training
seed (docs/results.md, "Pouring").

`task` checks the first target alone (every task check of diagonal and full W), `smooth` the others.
With the operator's scripted demonstrations the `task` target is missed (docs/results.md, "Pouring":
the hand is 0.31-0.33 rad from open, bound 0.3, when the tool leaves the bottle's place with diagonal
W; 0.45-1.1 rad with full W): its ctest is labelled `bug` and expected to fail until that is fixed.
"""
import json
import sys

TASK = ["hand_open_at_grasp", "hand_closed_at_grasp", "pour_tilt_seconds", "bottle_returned",
        "rest_position", "rest_orientation_deg"]
DEMOS = [f"demo_{k}" for k in range(7)]
SETUPS = DEMOS + ["swapped"] + [f"new_{k}" for k in range(5)]


def main():
    out = sys.argv[1]
    which = sys.argv[2] if len(sys.argv) > 2 else "all"
    if which not in ("all", "task", "smooth"):
        print(f"check_targets.py: the second argument must be task or smooth, not '{which}'")
        return 2
    m = lambda mode, s: json.load(open(f"{out}/{mode}/{s}/metrics.json"))["checks"]
    missed = []
    for mode, setups in (("diagonal", DEMOS + ["swapped"]), ("full", DEMOS)):
        if which == "smooth":
            break
        for s in setups:
            failed = [c for c in TASK if not m(mode, s)[c]["pass"]]
            if failed:
                missed.append(f"{mode} W on {s}: {', '.join(failed)} failed")
    smooth = sum(m("diagonal", s)["velocity_dips"]["value"] == 0 for s in DEMOS)
    if which == "task":
        smooth, setups = 7, []
    else:
        setups = SETUPS
    if smooth < 5:
        missed.append(f"diagonal W pauses at a hand-over on {7 - smooth} of 7 demonstrated set-ups")
    for s in setups:
        manual = m("manual", s)
        if manual["velocity_dips"]["value"] < 3:
            missed.append(f"manual sequence on {s}: {manual['velocity_dips']['value']} pauses (< 3)")
        for mode in ("diagonal", "full"):
            ratio = manual["mean_squared_jerk"]["value"] / m(mode, s)["mean_squared_jerk"]["value"]
            if ratio < 5:
                missed.append(f"{s}: {mode} W's mean squared jerk only {ratio:.1f}x lower than "
                              "the manual sequence's")
        if manual["pour_tilt_seconds"]["pass"]:
            missed.append(f"manual sequence on {s}: the pour duration is right (expected wrong)")
    for line in missed:
        print("missed:", line)
    print(f"{len(missed)} target(s) missed" if missed else "all asserted targets met")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
