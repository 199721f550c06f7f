#!/usr/bin/env python3
"""Writes the sweeping sample's manifests (<arm>_<weights>.json) from the fitted skills.

Each skill's config is the file `segue fit` wrote, skills/<arm>_<skill>[_orientation].json, named
by the manifest's `config_file` (the plugin ignores the weight covariance in it). The expected transition
phases of the `transitions` checks are subject 2's (data/transitions.json, the mean of its three
demonstrations). Usage: make_manifests.py [--check] — with --check, fail if a committed manifest
differs from what this script would write (run.sh calls it after refitting the skills).

<arm>_<weights>_state.json (diagonal and full W) are the same tasks with every VMP on its state phase
(`"phase": "state"`, docs/skills.md: each skill's phase is the hand's pose projected onto its path),
<arm>_<weights>_state_position.json with only the 4 position VMPs on it (the orientation VMPs on the
task's phase); state_phase.sh trains and compares them with the task-phase manifests
(docs/results.md).
"""
import json
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
SKILLS = {"left": ["approach", "hold", "place", "retreat"],
          "right": ["approach", "sweep", "place", "retreat"]}
# The training schedule of every model (docs/results.md reports its time).
TRAINING = {"gain": 1.0, "epochs": 1000, "full_epochs": 300, "batch": 100,
            "learning_rate": 0.03, "schedule": "cosine", "seed": 0}


def manifest(arm, weights, state_phase=""):
    names = SKILLS[arm]
    transitions = json.loads((HERE / "data" / "transitions.json").read_text())
    expected = transitions["subject2"][arm]["mean"]
    q0_row = (HERE / "data" / f"subject2_{arm}_1.csv").read_text().splitlines()[:2]
    header, first = q0_row[0].split(","), [float(v) for v in q0_row[1].split(",")]
    q0 = [first[i] for i, c in enumerate(header) if c.startswith("q_")]
    skills = []
    for name in names:  # position skills, then orientation skills: two softmax groups
        skills.append({"name": name, "plugin": "segue.vmp",
                       "config_file": f"skills/{arm}_{name}.json",
                       "bind": {"trajectory": "hand.position"}})
    for name in names:
        skills.append({"name": f"{name}_orientation", "plugin": "segue.vmp",
                       "config_file": f"skills/{arm}_{name}_orientation.json",
                       "bind": {"trajectory": "hand.orientation"}})
    for skill in skills[:len(names)] if state_phase == "position" else skills if state_phase else []:
        skill["config"] = {"phase": "state"}
    checks = []
    for d in range(3):
        checks.append({"name": f"path_rmse_demo{d + 1}", "type": "path_rmse",
                       "quantity": "hand.position", "demonstration": d})
    for d in range(3):
        checks.append({"name": f"orientation_rmse_demo{d + 1}", "type": "path_rmse",
                       "quantity": "hand.orientation", "demonstration": d})
    checks.append({"name": "transitions", "type": "transitions", "skills": names,
                   "expected": expected, "max": 0.02})
    checks.append({"name": "transitions_orientation", "type": "transitions",
                   "skills": [f"{n}_orientation" for n in names], "expected": expected})
    return {
        "format": "segue.task",
        "version": 1,
        "name": f"bimanual sweeping, {arm} arm, {weights} W" +
                {"": "", "all": ", state phase",
                 "position": ", state phase (position skills)"}[state_phase],
        "description": "Atlas v3 " + arm + " arm; 4 VMP skills on the hand position and 4 on its "
                       "orientation, fitted on subject 1 (skills/); sequencing learned from subject "
                       "2's 3 demonstrations (data/). " +
                       {"": "", "all": "Every VMP on its state phase (the hand projected onto "
                                       "its path). ",
                        "position": "The position VMPs on their state phase (the hand projected "
                                    "onto their path). "}[state_phase] +
                       "Written by make_manifests.py.",
        "robot": f"robots/atlas_{arm}.json",
        "quantities": {
            "hand.position": {"geometry": "euclidean", "dim": 3, "robot": {"position": "hand"}},
            "hand.orientation": {"geometry": "unit_quaternion", "dim": 4,
                                 "robot": {"orientation": "hand"}}},
        "skills": skills,
        "weights": {"type": weights, "hidden": [20, 20], "activation": "silu"},
        "training": dict({"demonstrations": [f"data/subject2_{arm}_{i}.csv" for i in (1, 2, 3)],
                          "columns": {"phase": "s", "hand.position": ["x", "y", "z"],
                                      "hand.orientation": ["qw", "qx", "qy", "qz"]}},
                         **TRAINING),
        "execution": {"steps": 400, "dt": 0.01, "gain": TRAINING["gain"], "damping": 1e-6,
                      "q0": q0},
        "checks": checks,
    }


def main():
    check = "--check" in sys.argv[1:]
    stale = []
    suffix = {"": "", "all": "_state", "position": "_state_position"}
    variants = [(w, "") for w in ("diagonal", "full", "baseline")] + \
        [(w, v) for v in ("all", "position") for w in ("diagonal", "full")]
    for arm in SKILLS:
        for weights, state_phase in variants:
            path = HERE / f"{arm}_{weights}{suffix[state_phase]}.json"
            text = json.dumps(manifest(arm, weights, state_phase), indent=2) + "\n"
            if check:
                if not path.exists() or path.read_text() != text:
                    stale.append(path.name)
            else:
                path.write_text(text)
    if stale:
        print("make_manifests.py: out of date with data/ (or this script): " + ", ".join(stale) +
              " (run samples/sweeping/make_manifests.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
