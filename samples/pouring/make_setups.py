#!/usr/bin/env python3
"""Set-ups and weight profiles of the pouring sample (docs/results.md, "Pouring").

The paper's pouring data is not public; this generator follows its description (docs/method.md §5 B):
7 demonstrations with the bottle moved within +-10 cm and the glass within +-20 cm of their nominal
places, by a scripted teacher whose timing varies like a person's. For each demonstration it writes
setups/demo_K.json (the manifest's variables: where the bottle is grasped, where the bottle is
held to pour, the number of steps) and profiles/demo_K.csv (the teacher's skill weights over the
phase); `segue generate` then executes the task's own skills with those weights on the WAM
(run.sh). It also writes the set-ups no demonstration used: setups/swapped.json (bottle and glass
exchanged) and setups/new_K.json (5 random set-ups inside the demonstrated ranges).

Deterministic: the same seed gives the same files. Usage: make_setups.py [--seed N] [--out DIR]
"""
import argparse
import json
import math
import os
import random

DT = 0.01
BOTTLE = (0.65, 0.0)  # nominal bottle place (x, y) [m] in the WAM base frame
GLASS = (0.60, 0.35)  # nominal glass place
GRASP_Z = 0.55        # height of the tool frame when it holds the bottle
POUR_OFFSET = (0.0, -0.12, 0.17)  # tool frame relative to the glass while pouring
SKILLS = ["approach", "pour", "place", "retreat", "open", "close"]
REST = (0.316299127883, 0.139998536928, 0.729939375107)  # the tool at q0 (the retreat attractor)
SPEED = 0.35          # [m/s] the arm skills' speed limit: max_step 0.07 at gain K = 0.05, dt 0.01
TILT, TURN = 1.66, 1.0  # the pour tilt [rad] and the skills' turn rate limit [rad/s]


def variables(bottle, glass, steps, demonstration):
    return {
        "grasp_position": [round(bottle[0], 4), round(bottle[1], 4), GRASP_Z],
        "pour_position": [round(glass[0] + POUR_OFFSET[0], 4), round(glass[1] + POUR_OFFSET[1], 4),
                          round(GRASP_Z + POUR_OFFSET[2], 4)],
        "steps": steps,
        "demonstration": demonstration,
    }


def ramp(t, start, width):
    """0 before start, 1 after start + width, a cosine in between."""
    if t <= start:
        return 0.0
    if t >= start + width:
        return 1.0
    return 0.5 - 0.5 * math.cos(math.pi * (t - start) / width)


def timeline(rng, setup):
    """The teacher's hand-over times [s]: like a person, it closes the hand as it arrives at the
    bottle and opens it as the bottle is back, so the times follow the distances the arm travels
    (at the skills' 0.35 m/s) and each is stretched by a person-like factor."""
    f = [rng.uniform(0.85, 1.15) for _ in range(6)]
    grasp, pour = setup["grasp_position"], setup["pour_position"]
    reach = math.dist(REST, grasp) / SPEED + 0.3   # rest -> bottle, with the final slow-down
    carry = max(math.dist(grasp, pour) / SPEED, TILT / TURN) + 0.3
    close = (reach - 0.25) * f[0]       # the hand starts closing just before the arm arrives
    pour_t = close + 0.3 * f[1]         # approach -> pour (blend of 0.4 s) while the hand closes
    place = pour_t + carry + 1.0 * f[2]  # move and tilt, hold the tilt, then place
    release = place + (carry - 0.25) * f[3]  # the hand opens as the bottle arrives
    retreat = release + 0.45 * f[4]     # place -> retreat once the hand is open
    end = retreat + (reach + 0.5) * f[5]
    return {"close": close, "pour": pour_t, "place": place, "release": release,
            "retreat": retreat, "end": end}


def profile(times):
    steps = int(round(times["end"] / DT)) + 1
    rows = []
    for t in range(steps):
        time = t * DT
        a_p = ramp(time, times["pour"], 0.4)
        p_pl = ramp(time, times["place"], 0.4)
        pl_r = ramp(time, times["retreat"], 0.4)
        w = {"approach": 1 - a_p, "pour": a_p * (1 - p_pl), "place": p_pl * (1 - pl_r),
             "retreat": pl_r}
        c = ramp(time, times["close"], 0.15) * (1 - ramp(time, times["release"], 0.15))
        w["close"], w["open"] = c, 1 - c
        rows.append([t / (steps - 1)] + [w[k] for k in SKILLS])
    return steps, rows


def place_pair(rng):
    """A bottle and a glass place in the demonstrated ranges, at least 25 cm apart."""
    while True:
        bottle = (BOTTLE[0] + rng.uniform(-0.1, 0.1), BOTTLE[1] + rng.uniform(-0.1, 0.1))
        glass = (GLASS[0] + rng.uniform(-0.2, 0.2), GLASS[1] + rng.uniform(-0.2, 0.2))
        if math.dist(bottle, glass) >= 0.25 and glass[1] > bottle[1] + 0.15:
            return bottle, glass


def write_json(path, value):
    with open(path + ".tmp", "w") as f:
        json.dump(value, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    args = parser.parse_args()
    rng = random.Random(args.seed)
    os.makedirs(os.path.join(args.out, "setups"), exist_ok=True)
    os.makedirs(os.path.join(args.out, "profiles"), exist_ok=True)
    for k in range(7):
        bottle, glass = place_pair(rng)
        setup = variables(bottle, glass, 0, k)
        steps, rows = profile(timeline(rng, setup))
        setup["steps"] = steps
        write_json(os.path.join(args.out, "setups", f"demo_{k}.json"), setup)
        with open(os.path.join(args.out, "profiles", f"demo_{k}.csv"), "w") as f:
            f.write("s," + ",".join("w_" + s for s in SKILLS) + "\n")
            for r in rows:
                f.write(",".join(f"{v:.6f}" for v in r) + "\n")
    # The runs of set-ups no demonstration used last as long as the teacher would take there.
    nominal = lambda setup: int(round(timeline(random.Random(0), setup)["end"] / DT)) + 1
    # Set-ups no demonstration used: the nominal places swapped, and 5 inside the ranges.
    setup = variables(GLASS, BOTTLE, 0, 0)
    setup["steps"] = nominal(setup)
    write_json(os.path.join(args.out, "setups", "swapped.json"), setup)
    for k in range(5):
        bottle, glass = place_pair(rng)
        setup = variables(bottle, glass, 0, 0)
        setup["steps"] = nominal(setup)
        write_json(os.path.join(args.out, "setups", f"new_{k}.json"), setup)


if __name__ == "__main__":
    main()
