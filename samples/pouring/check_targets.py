#!/usr/bin/env python3
"""Checks the pouring sample's targets on the output folder of run.sh (docs/results.md, "Pouring").

usage: check_targets.py OUT          exits 1, naming each target missed

Asserted (the paper's claims as numbers): diagonal and full W pass every task check on the 7
demonstrated set-ups and diagonal W on the swapped one; the diagonal runs have no pause at a
hand-over between arm skills on at least 5 of the 7 demonstrated set-ups while the manual sequence
pauses at every hand-over of the arm; the mean squared jerk of both is at least 5x lower than the
manual sequence's on every set-up; the manual sequence misses the pour duration. The full model's
other results (swapped and new set-ups, pauses) are reported only: they depend on the training
seed (docs/results.md, "Pouring").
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
    for mode, setups in (("diagonal", DEMOS + ["swapped"]), ("full", DEMOS)):
        for s in setups:
            failed = [c for c in TASK if not m(mode, s)[c]["pass"]]
            if failed:
                missed.append(f"{mode} W on {s}: {', '.join(failed)} failed")
    smooth = sum(m("diagonal", s)["velocity_dips"]["value"] == 0 for s in DEMOS)
    if smooth < 5:
        missed.append(f"diagonal W pauses at a hand-over on {7 - smooth} of 7 demonstrated set-ups")
    for s in SETUPS:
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
