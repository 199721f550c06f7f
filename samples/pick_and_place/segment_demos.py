#!/usr/bin/env python3
"""Cuts the reference demonstrations (data/demo_single.csv, data/demo0..7.csv) into the pick and the
place segments that `fit_skills.sh` fits the pick and place DS skills on, by the gripper's state:

  grasp    = the first sample at which every finger joint is within 0.1 rad of the close target
             (the tolerance of the manifests' grasp_at_pick check);
  release  = the first sample after the grasp at which every finger joint is within 0.1 rad of the
             open target;
  leave    = the first sample after the grasp at which the wrist moves by more than 1 % of the
             demonstration's largest wrist displacement per step (the wrist is at rest, holding the
             object, between the grasp and the departure to the place);
  pick     = samples 0 .. grasp        (the approach to the object, which ends when the hand holds it)
  place    = samples leave - 1 .. release (from the grasp position to the place, until the hand has
             let go)

A segment that does not end within 0.05 of its goal is left out, since a DS fit takes the segment's
end as its attractor: demo1's and demo7's pick goals and demo5's place goal are out of the arm's reach
(the wrist stops 0.23, 0.49 and 0.89 away), and demo2's release completes 0.052 before its place goal.
fit_skills.sh fits on demo_single's segments only (docs/results.md, "Fitted pick and place skills",
compares fits on all the kept segments).

Each segment's wrist position (x, y) is written relative to that demonstration's goal (its pick goal
for the pick segment, its place goal for the place segment; data/demos.json), so that all
demonstrations share one attractor at the origin; a manifest moves it to its own goal (`attractor`).
The time column t is the sample index times the control period dt (0.01 s, data/demos.json), so the
fitted DS moves at the demonstrated speed in the manifests' control loop.

Usage: segment_demos.py OUT_DIR   (writes OUT_DIR/pick_<demo>.csv, OUT_DIR/place_<demo>.csv and
OUT_DIR/segments.json, the sample indices of every cut). Deterministic: the committed
data/segments/ is this script's output, which fit_skills.sh checks byte for byte.
"""
import csv
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEMOS = ["demo_single"] + [f"demo{i}" for i in range(8)]
FINGERS = ["q_lf0", "q_lf1", "q_lf2", "q_rf0", "q_rf1", "q_rf2"]
OPEN = [math.pi / 2, -math.pi / 3, 0.0, -math.pi / 2, math.pi / 3, 0.0]
CLOSE = [math.pi / 2, -math.pi / 2, -math.pi / 3, -math.pi / 2, math.pi / 2, math.pi / 3]
TOLERANCE = 0.1  # rad, as the grasp_at_pick and release_at_end checks
AT_REST = 0.01  # of the largest wrist displacement per step
REACHED = 0.05  # a segment ending farther from its goal is left out


def within(row, target):
    return max(abs(float(row[c]) - t) for c, t in zip(FINGERS, target)) <= TOLERANCE


def first(rows, start, predicate, what, name):
    for i in range(start, len(rows)):
        if predicate(i):
            return i
    sys.exit(f"segment_demos.py: data/{name}.csv: {what} never happens")


def cut(name, setup):
    with open(os.path.join(HERE, "data", name + ".csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    wrist = [(float(r["x"]), float(r["y"])) for r in rows]
    step = [math.dist(wrist[i], wrist[i + 1]) for i in range(len(wrist) - 1)]
    grasp = first(rows, 0, lambda i: within(rows[i], CLOSE), "the grasp (fingers closed)", name)
    release = first(rows, grasp, lambda i: within(rows[i], OPEN), "the release (fingers open)", name)
    leave = first(rows, grasp, lambda i: step[i] > AT_REST * max(step), "the departure", name)
    dt = setup["dt"]
    pick_goal = setup["pick_goal"]["position"]
    place_goal = setup["place_goal"]["position"]
    segments = {"pick": (0, grasp, pick_goal), "place": (leave - 1, release, place_goal)}
    return rows, wrist, dt, segments, {"grasp": grasp, "leave": leave, "release": release}


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: segment_demos.py OUT_DIR")
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(HERE, "data", "demos.json")) as f:
        setups = json.load(f)
    summary = {}
    for name in DEMOS:
        setup = setups["single" if name == "demo_single" else name]
        rows, wrist, dt, segments, cuts = cut(name, setup)
        summary[name] = {"samples": len(rows), **cuts}
        for skill, (begin, end, goal) in segments.items():
            miss = math.dist(wrist[end], goal)
            if miss > REACHED:
                summary[name][skill] = f"left out: ends {miss:.3f} from its goal"
                continue
            with open(os.path.join(out, f"{skill}_{name}.csv"), "w", newline="") as f:
                f.write("t,x,y\n")
                for i in range(begin, end + 1):
                    x, y = wrist[i][0] - goal[0], wrist[i][1] - goal[1]
                    f.write(f"{(i - begin) * dt:.2f},{x!r},{y!r}\n")
            summary[name][skill] = [begin, end]
    with open(os.path.join(out, "segments.json"), "w") as f:
        json.dump(summary, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
