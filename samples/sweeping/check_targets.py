#!/usr/bin/env python3
"""The sweeping sample's table and targets, from the outputs of run.sh.

Usage: check_targets.py OUT table | reproduction | transitions | state_phase | state_stall
  table         print one row per manifest (path RMSE per subject-2 demonstration, transitions,
                training and control-step time)
  reproduction  exit 1 unless, for each arm, full W's path RMSE is at most half the diagonal
                model's on every subject-2 demonstration (the paper's claim, issue 8)
  transitions   exit 1 unless, for each arm, full W's weight crossings are within 0.02 of subject
                2's transitions (the `transitions` check of the manifests)
  state_phase   print task phase against state phase (the *_state.json manifests, state_phase.sh):
                path RMSE, both transition measures and each hand-over's phases
  state_stall   exit 1 unless the right arm's diagonal-W state-phase models (every VMP, and the
                position VMPs only) reproduce subject 2 within 1.1x the task phase's worst path RMSE
                on every demonstration: a stalled skill (docs/results.md, "With the state phase")
                left them at 7.9-15.7 cm against 4.1-4.3 cm (state_phase.sh --check-stall)

Two transition measures: "w-cross", the manifests' `transitions` check (the first phase at which
skill k+1's weight reaches skill k's, max over the three hand-overs of |that - subject 2's|); and
"speed-min", the phase of the reproduced hand's slowest point within +-0.08 of each of subject 2's
transitions (the demonstrated segments end at rest), max |that - subject 2's|.
"""
import csv
import json
import math
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
ARMS = ("left", "right")
WEIGHTS = ("diagonal", "full", "baseline")


def metrics(out, name):
    return json.loads((out / name / "metrics.json").read_text())["checks"]


def speed_minima(out, name, expected):
    rows = list(csv.DictReader(open(out / name / "trajectory.csv")))
    s = [float(r["phase"]) for r in rows]
    p = [[float(r[f"hand.position[{i}]"]) for i in range(3)] for r in rows]
    speed = [math.dist(p[t], p[t - 1]) for t in range(1, len(p))]
    found = []
    for b in expected:
        window = [t for t in range(len(speed)) if abs(s[t + 1] - b) <= 0.08]
        found.append(s[min(window, key=lambda t: speed[t]) + 1])
    return found, max(abs(f - b) for f, b in zip(found, expected))


def expected_transitions(arm):
    return json.loads((HERE / "data" / "transitions.json").read_text())["subject2"][arm]["mean"]


def value(checks, name):
    v = checks.get(name, {}).get("value")
    return float("nan") if v is None else v


def table(out):
    print(f"{'manifest':<16} {'path RMSE [cm] demo 1/2/3':>26} {'ori [deg]':>9} "
          f"{'w-cross':>8} {'speed-min':>9} {'train_s':>8} {'step_us':>8}")
    for arm in ARMS:
        expected = expected_transitions(arm)
        for w in WEIGHTS:
            name = f"{arm}_{w}"
            c = metrics(out, name)
            rmse = " / ".join(f"{100 * value(c, f'path_rmse_demo{d}'):.2f}" for d in (1, 2, 3))
            ori = sum(value(c, f"orientation_rmse_demo{d}") for d in (1, 2, 3)) / 3 * 180 / math.pi
            _, motion = speed_minima(out, name, expected)
            train = json.loads((out / f"{name}.train.json").read_text())["train_seconds"]
            bench = json.loads((out / f"{name}.bench.json").read_text())["step_us_median"]
            print(f"{name:<16} {rmse:>26} {ori:>9.2f} {value(c, 'transitions'):>8.3f} "
                  f"{motion:>9.3f} {train:>8.2f} {bench:>8.1f}")
        print(f"{'':<16} subject 2's transitions (mean of 3 demos): "
              + ", ".join(f"{b:.3f}" for b in expected))
    print("w-cross: first crossing of consecutive skills' weights; speed-min: the reproduced hand's "
          "slowest point near each transition; both max |phase - subject 2's|.")


def crossings(out, name, skills):
    """Each hand-over's phase as the `transitions` check finds it: the first phase, after the previous
    hand-over, at which skill k+1's weight reaches skill k's."""
    rows = list(csv.DictReader(open(out / name / "trajectory.csv")))
    s = [float(r["phase"]) for r in rows]
    w = [[float(r[f"w_{k}"]) for k in skills] for r in rows]
    found, t = [], 0
    for i in range(len(skills) - 1):
        while t < len(s) and w[t][i + 1] < w[t][i]:
            t += 1
        if t == len(s):
            found.append(float("nan"))
            break
        found.append(s[t])
        t += 1
    return found


def state_phase(out):
    names = {"left": ["approach", "hold", "place", "retreat"],
             "right": ["approach", "sweep", "place", "retreat"]}
    print(f"{'manifest':<26} {'path RMSE [cm] demo 1/2/3':>26} {'w-cross':>8} {'hand-overs (weights)':>22} "
          f"{'speed-min':>9} {'hand-overs (slowest)':>22}")
    for arm in ARMS:
        expected = expected_transitions(arm)
        for w in ("diagonal", "full"):
            for suffix in ("", "_state", "_state_position"):
                name = f"{arm}_{w}{suffix}"
                c = metrics(out, name)
                rmse = " / ".join(f"{100 * value(c, f'path_rmse_demo{d}'):.2f}" for d in (1, 2, 3))
                cross = " ".join(f"{v:.3f}" for v in crossings(out, name, names[arm]))
                slow, motion = speed_minima(out, name, expected)
                print(f"{name:<26} {rmse:>26} {value(c, 'transitions'):>8.3f} {cross:>22} "
                      f"{motion:>9.3f} {' '.join(f'{v:.3f}' for v in slow):>22}")
        print(f"{'':<26} subject 2's transitions: " + " ".join(f"{b:.3f}" for b in expected))


def state_stall(out):
    task = metrics(out, "right_diagonal")
    bound = 1.1 * max(value(task, f"path_rmse_demo{d}") for d in (1, 2, 3))
    ok = True
    for name in ("right_diagonal_state", "right_diagonal_state_position"):
        c = metrics(out, name)
        worst = max(value(c, f"path_rmse_demo{d}") for d in (1, 2, 3))
        good = worst <= bound
        ok &= good
        print(f"{name}: worst path RMSE {100 * worst:.2f} cm, task phase's x 1.1 {100 * bound:.2f} cm "
              f"({'ok' if good else 'FAILS: the state phase stalls'})")
    return ok


def reproduction(out):
    ok = True
    for arm in ARMS:
        d, f = metrics(out, f"{arm}_diagonal"), metrics(out, f"{arm}_full")
        for k in (1, 2, 3):
            ratio = value(d, f"path_rmse_demo{k}") / value(f, f"path_rmse_demo{k}")
            good = ratio >= 2.0
            ok &= good
            print(f"{arm} arm, subject-2 demo {k}: diagonal / full path RMSE = {ratio:.2f} "
                  f"({'ok' if good else 'FAILS the target >= 2'})")
    return ok


def transitions(out):
    ok = True
    for arm in ARMS:
        v = value(metrics(out, f"{arm}_full"), "transitions")
        good = v <= 0.02
        ok &= good
        print(f"{arm} arm, full W: weight crossings within {v:.3f} of subject 2's transitions "
              f"({'ok' if good else 'FAILS the target <= 0.02'})")
    return ok


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("table", "reproduction", "transitions",
                                                  "state_phase", "state_stall"):
        print(__doc__, file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    mode = sys.argv[2]
    if mode == "table":
        table(out)
        return 0
    if mode == "state_phase":
        state_phase(out)
        return 0
    check = {"reproduction": reproduction, "transitions": transitions, "state_stall": state_stall}
    return 0 if check[mode](out) else 1


if __name__ == "__main__":
    sys.exit(main())
