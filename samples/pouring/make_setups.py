#!/usr/bin/env python3
"""Set-ups and operator scripts of the pouring sample (docs/results.md, "Pouring").

The paper's pouring data is not public; this generator follows its description (docs/method.md §5 B):
7 demonstrations with the bottle moved within +-10 cm and the glass within +-20 cm of their nominal
places, made by an operator whose timing varies like a person's. For each demonstration it writes
setups/demo_K.json (the manifest's variables: where the bottle is grasped, where the bottle is
held to pour, the number of steps) and scripts/demo_K.json (the operator's script: Cartesian
keyframes of the hand with their times, and the hand's closing and opening); `script_demos`
turns a script into the demonstration through the robot's inverse kinematics (run.sh). It also
writes the set-ups no demonstration used: setups/swapped.json (bottle and glass exchanged) and
setups/new_K.json (5 random set-ups inside the demonstrated ranges), which last as long as the
operator's nominal script there.

The previous demonstrations, made by the task's own skills (`segue generate` with a scripted
weight profile), are kept in replayed/: replayed/setups/*.json and replayed/profiles/demo_K.csv are
written from the same seed (the set-ups' places are the same; only their steps differ).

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

# The operator (scripts/). Orientations (w, x, y, z) of the tool: held to grasp (the approach skill's),
# tilted to pour (the pour skill's), at rest (the tool at q0).
Q_GRASP = (0.7071067811865476, 0.0, 0.7071067811865476, 0.0)
Q_POUR = (0.4777144171082283, -0.5213338044735687, 0.4777144171082283, -0.5213338044735687)
Q_REST = (0.707106781187, 0.0, 0.707106781182, -2.59734823731e-06)
Q0 = [0, -0.4, 0, 2.6, 0, -0.629203673205, 0, 0, 0, 0, 0, 0]  # the task's execution q0
OPEN, CLOSED = [0.0] * 5, [1.3, 1.5, 1.5, 1.5, 1.5]  # the hand skills' targets
HAND = ["thumb", "index", "middle", "ring", "little"]
OPERATOR_SPEED = 0.23  # [m/s] the operator's mean hand speed over a segment
REACH_SPEED = 0.14  # [m/s] ... out of the rest pose and back (the shoulder's 0.75 rad/s limit)
PREGRASP = (-0.10, 0.0, 0.06)  # where the hand comes from to the bottle, relative to the grasp
LIFT = 0.08  # [m] the bottle lifted before it is carried, and lowered onto its place
RETREAT = (-0.10, 0.0, 0.03)  # where the hand backs off to after letting go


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


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def turned(frm, to, fraction):
    """The orientation `fraction` of the way from `frm` to `to` along the geodesic (world frame);
    a fraction above 1 turns further."""
    d = qmul(to, (frm[0], -frm[1], -frm[2], -frm[3]))
    if d[0] < 0:
        d = tuple(-v for v in d)
    half = math.atan2(math.sqrt(d[1] ** 2 + d[2] ** 2 + d[3] ** 2), d[0])
    axis = [v / math.sin(half) for v in d[1:]]
    h = fraction * half
    q = qmul((math.cos(h), *[math.sin(h) * v for v in axis]), frm)
    return [round(v, 12) for v in q]


def operator_script(rng, setup):
    """The operator's script for a set-up: keyframes of the tool position (stops and via points),
    of its orientation and of the hand, with their times [s]. With rng, the demonstration's own
    timing (every duration stretched by a factor in [0.85, 1.15]) and keyframes (the grasp and the
    put-back within +-4 mm, the pour pose within +-8 mm and its tilt within +-5 %, the via points
    within +-1 to 1.5 cm); without, the nominal script (every factor 1, no offset)."""
    uniform = rng.uniform if rng else (lambda a, b: 0.5 * (a + b))
    f = lambda: uniform(0.85, 1.15)
    near = lambda point, offset, r: [round(p + o + uniform(-r, r), 6) for p, o in
                                     zip(point, offset)]
    duration = lambda a, b, minimum, speed=OPERATOR_SPEED: max(minimum, math.dist(a, b) / speed) * f()
    grasp, pour = setup["grasp_position"], setup["pour_position"]
    rest = list(REST)
    grasp_at = near(grasp, (0, 0, 0), 0.004)
    pregrasp = near(grasp, PREGRASP, 0.015)
    lifted = near(grasp_at, (0, 0, LIFT), 0.01)
    pour_at = near(pour, (0, 0, 0), 0.008)
    above = near(grasp, (0, 0, LIFT), 0.01)
    back = near(grasp, (0, 0, 0), 0.004)
    away = near(back, RETREAT, 0.015)
    tilted = turned(Q_GRASP, Q_POUR, uniform(0.95, 1.05))

    t = 0.15 * f()  # the operator's reaction at the start
    position = [(0.0, rest, True), (t, rest, True)]
    key = lambda point, stop: position.append((t, point, stop))
    t += duration(rest, pregrasp, 0.5, REACH_SPEED); t_pregrasp = t; key(pregrasp, False)
    t += duration(pregrasp, grasp_at, 0.6); key(grasp_at, True)              # grasp approach
    close_start = t + 0.05 * f(); close_end = close_start + 0.9 * f()        # grasp
    t = close_end + 0.1 * f(); key(grasp_at, True)
    t += duration(grasp_at, lifted, 0.5); key(lifted, False)                  # lift
    t += duration(lifted, pour_at, 0.8); key(pour_at, True)                  # over the glass
    tilt_start = t - 0.3 * f()                     # the tilt starts as the bottle arrives
    tilt_end = tilt_start + 2.0 * f()              # tilt
    hold_end = tilt_end + 1.2 * f()                # hold
    untilt_end = hold_end + 1.6 * f()              # untilt
    t = untilt_end - 0.2 * f(); key(pour_at, True)  # and leaves as it is nearly upright
    t += duration(pour_at, above, 0.8); key(above, False)
    t += duration(above, back, 0.6); key(back, True)                         # put back
    open_start = t + 0.05 * f(); open_end = open_start + 0.9 * f()
    t = open_end + 0.1 * f(); key(back, True)
    t += duration(back, away, 0.5); t_away = t; key(away, False)             # retreat
    t += duration(away, rest, 0.8, REACH_SPEED); t_rest = t; key(rest, True)
    end = t + 0.3 * f()
    orientation = [(0.0, Q_REST), (t_pregrasp, Q_GRASP), (tilt_start, Q_GRASP), (tilt_end, tilted),
                   (hold_end, tilted), (untilt_end, Q_GRASP), (t_away, Q_GRASP), (t_rest, Q_REST)]
    hand = [(0.0, OPEN), (close_start, OPEN), (close_end, CLOSED), (open_start, CLOSED),
            (open_end, OPEN)]
    r = lambda v: round(v, 6)
    return {
        "frame": "tool",
        "dt": DT,
        "steps": int(round(end / DT)) + 1,
        "q0": Q0,
        "position": [{"t": r(t), "value": p, "stop": s} for t, p, s in position],
        "orientation": [{"t": r(t), "value": list(q)} for t, q in orientation],
        "joints": {"names": HAND, "keys": [{"t": r(t), "value": v} for t, v in hand]},
    }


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
    operator = random.Random(args.seed + 1)  # the operator's timing: the places stay rng's
    for folder in ("setups", "scripts", "replayed/setups", "replayed/profiles"):
        os.makedirs(os.path.join(args.out, folder), exist_ok=True)
    out = lambda *parts: os.path.join(args.out, *parts)
    for k in range(7):
        bottle, glass = place_pair(rng)
        setup = variables(bottle, glass, 0, k)
        steps, rows = profile(timeline(rng, setup))
        write_json(out("replayed", "setups", f"demo_{k}.json"), dict(setup, steps=steps))
        with open(out("replayed", "profiles", f"demo_{k}.csv"), "w") as f:
            f.write("s," + ",".join("w_" + s for s in SKILLS) + "\n")
            for r in rows:
                f.write(",".join(f"{v:.6f}" for v in r) + "\n")
        script = operator_script(operator, setup)
        write_json(out("scripts", f"demo_{k}.json"), script)
        write_json(out("setups", f"demo_{k}.json"), dict(setup, steps=script["steps"]))
    # The runs of set-ups no demonstration used last as long as the teacher would take there
    # (replayed: the skills' teacher; now: the operator's nominal script).
    nominal = lambda setup: int(round(timeline(random.Random(0), setup)["end"] / DT)) + 1
    # Set-ups no demonstration used: the nominal places swapped, and 5 inside the ranges.
    unseen = [("swapped", variables(GLASS, BOTTLE, 0, 0))]
    for k in range(5):
        bottle, glass = place_pair(rng)
        unseen.append((f"new_{k}", variables(bottle, glass, 0, 0)))
    for name, setup in unseen:
        write_json(out("replayed", "setups", f"{name}.json"), dict(setup, steps=nominal(setup)))
        write_json(out("setups", f"{name}.json"),
                   dict(setup, steps=operator_script(None, setup)["steps"]))


if __name__ == "__main__":
    main()
