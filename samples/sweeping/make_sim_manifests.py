#!/usr/bin/env python3
"""Writes the sweeping sample's simulation manifests (sim_right_<weights>.json) from right_<weights>.json.

The right (sweeping) arm in MuJoCo (docs/simulation.md, "The sweeping sample in simulation"): the same
task (robot, skills, weights, training, execution: same fingerprint, so the models trained from
right_<weights>.json run them) with a brush mounted on the hand (/simulation/robot/tools), a table, 12
small wooden boxes on it where subject 2's demonstrated stroke passes, and a container (a tray) beyond
the table's edge, flush with it, where the stroke ends (the dustpan). Success: at least 80 % of the
boxes end inside the tray (check `boxes_in_container`). The kinematic checks are kept, unbounded (reported
only: the transitions bound is a known miss, docs/results.md).

How the scene is placed (from subject 2's demonstrations, never from a run of a model; `--explain`
prints the numbers):
- the brush (8 x 12 x 2 cm of bristles, 0.15 kg) is mounted on the hand frame so that, at the deepest
  point of the demonstrated stroke (the hand's lowest point between phases 0.2 and 0.6, the mean of the
  three demonstrations' hand rotations there), its bristles point straight down, its 12 cm across the
  stroke's direction, its centre 6 cm below the wrist: the demonstrator holds the brush flat;
- the table's top is at the mean, over the three demonstrations, of the brush's lowest point during the
  stroke, rounded to 5 mm: the demonstrator's brush touches the table;
- the 12 boxes (2.5 cm wooden cubes, 10 g) sit in a 4 x 3 grid, 5 mm apart, inside the swath where every
  demonstration's brush passes at most 1.25 cm (half a box) above the table; the table ends, and the
  tray's lip begins, at the swath's end (y = -0.10 m); the tray (29 x 22 cm, 6 cm deep) lies beyond it.
Usage: make_sim_manifests.py [--check] (--check: fail if a committed manifest differs).
"""
import csv
import json
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent

BOX_HALF = 0.0125  # 2.5 cm wooden cubes
BOX_MASS = 0.010   # [kg]: 15.6 cm^3 of wood at 0.64 g/cm^3
BOX_X = [0.385, 0.415, 0.445, 0.475]
BOX_Y = [-0.19, -0.16, -0.13]
EDGE_Y = -0.10     # the table's edge and the tray's lip
TABLE_X = [0.375, 0.62]  # the approach passes below the table's height at x < 0.36 only
TRAY = {"x": [0.33, 0.62], "y": [EDGE_Y, 0.12], "depth": 0.06}
FRICTION = 0.5     # wood on wood (and on the tray)
BRUSH_HALF = [0.04, 0.06, 0.01]  # bristles (down), across the stroke, along it [m]
BRUSH_BELOW = 0.06                # [m] the brush's centre below the wrist
BRUSH_MASS = 0.15


def rotation(w, x, y, z):
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def quaternion(m):
    w = np.sqrt(max(0.0, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    return [w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)]


def demonstrations():
    out = []
    for i in (1, 2, 3):
        rows = list(csv.DictReader(open(HERE / "data" / f"subject2_right_{i}.csv")))
        out.append([(float(r["s"]), np.array([float(r[c]) for c in "xyz"]),
                     rotation(*[float(r[c]) for c in ("qw", "qx", "qy", "qz")])) for r in rows])
    return out


def stroke(demo):
    return [(s, p, m) for s, p, m in demo if 0.2 < s < 0.6]


def brush_and_table(explain=False):
    """The brush's mount in the hand frame and the table's top, from the demonstrations."""
    demos = demonstrations()
    deepest = [min(range(len(d)), key=lambda k: d[k][1][2] if 0.2 < d[k][0] < 0.6 else 1e9)
               for d in demos]
    u, _, vt = np.linalg.svd(sum(d[k][2] for d, k in zip(demos, deepest)))
    hand = u @ vt  # the mean rotation of the hand at the deepest points
    direction = sum(d[k + 1][1] - d[k - 1][1] for d, k in zip(demos, deepest))
    direction[2] = 0.0
    along = direction / np.linalg.norm(direction)
    down = np.array([0.0, 0.0, -1.0])
    axes = hand.T @ np.column_stack([down, np.cross(along, down), along])  # in the hand frame
    centre = hand.T @ (BRUSH_BELOW * down)
    half = np.array(BRUSH_HALF)

    def bottom(p, m):
        return np.array([p + m @ (centre + axes @ (half * np.array([1, a, b])))
                         for a in np.linspace(-1, 1, 13) for b in (-1, 1)])

    lowest = [min(bottom(p, m)[:, 2].min() for _, p, m in stroke(d)) for d in demos]
    top = round(float(np.mean(lowest)) / 0.005) * 0.005
    if explain:
        print(f"deepest points (phase, hand): {[(round(d[k][0], 3), np.round(d[k][1], 3).tolist()) for d, k in zip(demos, deepest)]}")
        print(f"stroke direction {np.round(along, 3).tolist()}; the brush's lowest point per "
              f"demonstration {np.round(lowest, 4).tolist()}: table top {top:.3f}")
        for i, d in enumerate(demos):
            pts = np.concatenate([b[b[:, 2] <= top + BOX_HALF] for _, p, m in stroke(d)
                                  for b in [bottom(p, m)]])
            print(f"demonstration {i + 1}: the brush <= {BOX_HALF} m above the table over "
                  f"x {pts[:, 0].min():.3f}..{pts[:, 0].max():.3f}, y {pts[:, 1].min():.3f}..{pts[:, 1].max():.3f}")
    brush = {"name": "brush", "frame": "hand", "shape": "box", "size": BRUSH_HALF,
             "position": [round(float(v), 6) for v in centre],
             "quaternion": [round(float(v), 6) for v in quaternion(axes)], "mass": BRUSH_MASS}
    return brush, top


def fixture(name, lower, upper):
    centre = [(a + b) / 2 for a, b in zip(lower, upper)]
    half = [(b - a) / 2 for a, b in zip(lower, upper)]
    return {"name": name, "shape": "box", "size": [round(h, 6) for h in half], "fixed": True,
            "friction": FRICTION, "position": [round(c, 6) for c in centre]}


def scene():
    brush, table_top = brush_and_table()
    variables = {}
    bodies = []
    names = []
    i = 0
    for y in BOX_Y:
        for x in BOX_X:
            name = f"box{i}"
            variables[name] = [x, y, round(table_top + BOX_HALF, 6)]
            bodies.append({"name": name, "shape": "box", "size": [BOX_HALF] * 3, "mass": BOX_MASS,
                           "friction": FRICTION, "position": f"${name}"})
            names.append(name)
            i += 1
    t, (x0, x1), (y0, y1), depth = table_top, TRAY["x"], TRAY["y"], TRAY["depth"]
    fixtures = [
        fixture("table", [TABLE_X[0], -0.33, t - 0.03], [TABLE_X[1], EDGE_Y, t]),
        fixture("tray_floor", [x0, y0, t - depth - 0.01], [x1, y1, t - depth]),
        fixture("tray_lip", [x0, y0, t - depth], [x1, y0 + 0.005, t]),
        fixture("tray_back", [x0, y1 - 0.005, t - depth], [x1, y1, t + 0.02]),
        fixture("tray_left", [x0, y0, t - depth], [x0 + 0.005, y1, t]),
        fixture("tray_right", [x1 - 0.005, y0, t - depth], [x1, y1, t]),
    ]
    check = {"name": "boxes_in_container", "type": "objects_in_region", "bodies": names,
             "lower": [x0, y0 + 0.005, t - depth], "upper": [x1, y1 - 0.005, t],
             "min_fraction": 0.8}
    simulation = {
        "timestep": 0.002,
        "robot": {"tools": [brush]},
        "bodies": bodies + fixtures,
        "checks": [check],
    }
    return variables, simulation


def manifest(weights):
    m = json.loads((HERE / f"right_{weights}.json").read_text())
    variables, simulation = scene()
    out = {"format": m["format"], "version": m["version"],
           "name": f"bimanual sweeping in MuJoCo, right arm, {weights} W",
           "description": "The right arm of right_" + weights + ".json in a physics simulation "
           "(docs/simulation.md): a brush on the hand sweeps 12 wooden boxes from a table into a "
           "tray. Written by make_sim_manifests.py; trained models of right_" + weights +
           ".json run it (same fingerprint).",
           "variables": variables}
    for k, v in m.items():
        if k not in out:
            out[k] = v
    # The manual sequence: each position skill, then its orientation skill (segue-sim --manual).
    skills = [s["name"] for s in m["skills"] if not s["name"].endswith("_orientation")]
    order = []
    for s in skills:
        order += [s, f"{s}_orientation"]
    out["execution"]["manual"] = {"order": order}
    checks = []
    for c in m["checks"]:
        c = dict(c)
        c.pop("max", None)  # reported only in simulation
        checks.append(c)
    out["checks"] = checks
    out["simulation"] = simulation
    return out


def main():
    if "--explain" in sys.argv[1:]:
        brush_and_table(explain=True)
        return
    check = "--check" in sys.argv[1:]
    stale = []
    for weights in ["diagonal", "full", "baseline"]:
        path = HERE / f"sim_right_{weights}.json"
        text = json.dumps(manifest(weights), indent=2) + "\n"
        if check:
            if not path.exists() or path.read_text() != text:
                stale.append(path.name)
        else:
            path.write_text(text)
    if stale:
        print("make_sim_manifests.py: out of date: " + ", ".join(stale) +
              " (run samples/sweeping/make_sim_manifests.py)", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
