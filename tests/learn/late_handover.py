#!/usr/bin/env python3
"""A hand-over late in the phase must be learnt with the default settings (issue: diagonal training
from a random start kept w_close = 1 to the end, with a low loss and no word, on every seed).

The task: a 5-joint planar arm (links 0.5, 0.4, 0.3, 0.2, 0.15) with a 2-joint finger; reach A, close at
s = 0.30, move to B (s = 0.55), open at s = 0.85; one demonstration made by `segue generate` from the
true profile (tools/randtasks/generate_task.py writes it). Trained with the default settings on seeds
0, 1 and 2: the skill weights over the run are within RMSE 0.05 of the profile and the fingers end open.
With "init": "random" (the old behaviour) the result is printed for the record.

Usage: late_handover.py SEGUE WORK_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "randtasks"))
import generate_task as gt  # noqa: E402

segue, work = sys.argv[1], os.path.abspath(sys.argv[2])
lengths = [0.5, 0.4, 0.3, 0.2, 0.15]
reach = sum(lengths)
q0 = [0.3, 0.4, 0.3, 0.2, 0.1]
a, b = 1.2, -0.3  # goal directions [rad]
task = {
    "seed": "late_handover", "lengths": lengths, "reach": reach, "finger_lengths": [0.06, 0.05],
    "arm_joints": 5, "fingers": 2,
    "skills": [
        {"name": "reachA", "kind": "both", "group": "wrist", "segments": [0],
         "goal": [0.8 * reach * math.cos(a), 0.8 * reach * math.sin(a)], "orientation": [math.cos(a), math.sin(a)]},
        {"name": "reachB", "kind": "both", "group": "wrist", "segments": [1],
         "goal": [0.7 * reach * math.cos(b), 0.7 * reach * math.sin(b)], "orientation": [math.cos(b), math.sin(b)]},
        {"name": "open", "kind": "fingers", "group": "fingers", "segments": [0, 2],
         "target": [gt.FINGER_OPEN] * 2},
        {"name": "close", "kind": "fingers", "group": "fingers", "segments": [1],
         "target": [gt.FINGER_CLOSE] * 2},
    ],
    "phases": {"wrist": [0.55], "fingers": [0.30, 0.85]},
    "setups": [q0 + [(gt.FINGER_OPEN + gt.FINGER_CLOSE) / 2] * 2],
}
os.makedirs(work, exist_ok=True)
gt.write_task(task, work, segue)
profile = list(csv.DictReader(open(os.path.join(work, "profile.csv"))))
ps = [float(r["s"]) for r in profile]


def true_weight(name, s):
   for i in range(1, len(ps)):
      if s <= ps[i]:
         t = (s - ps[i - 1]) / (ps[i] - ps[i - 1])
         return (1 - t) * float(profile[i - 1]["w_" + name]) + t * float(profile[i]["w_" + name])
   return float(profile[-1]["w_" + name])


def outcome(manifest, seed):
   model = os.path.join(work, f"{os.path.basename(manifest)}.{seed}.model.json")
   run = os.path.join(work, f"run_{os.path.basename(manifest)}_{seed}")
   train = subprocess.run([segue, "train", manifest, "-o", model, "--seed", str(seed), "--json"],
                          capture_output=True, text=True, check=True)
   subprocess.run([segue, "run", manifest, "--model", model, "-o", run, "--quiet"], check=False)
   rows = list(csv.DictReader(open(os.path.join(run, "trajectory.csv"))))
   names = [s["name"] for s in task["skills"]]
   sq = [(float(r["w_" + n]) - true_weight(n, float(r["phase"]))) ** 2 for r in rows for n in names]
   rmse = math.sqrt(sum(sq) / len(sq))
   last = rows[-1]
   open_error = max(abs(float(last[f"q_f{j}"]) - gt.FINGER_OPEN) for j in range(2))
   flagged = json.loads(train.stdout)["diagnostics"]["flagged"]
   return rmse, open_error, flagged


failures = []
for seed in (0, 1, 2):
   rmse, open_error, flagged = outcome(os.path.join(work, "task_diagonal.json"), seed)
   print(f"seed {seed}: weight RMSE {rmse:.4f}, finger error at the end {open_error:.4f} rad, "
         f"diagnostics {'flagged' if flagged else 'clean'}")
   if rmse > 0.05 or open_error > 0.1:
      failures.append(seed)
m = json.load(open(os.path.join(work, "task_diagonal.json")))
m["training"]["init"] = "random"
random_manifest = os.path.join(work, "task_random_init.json")
json.dump(m, open(random_manifest, "w"), indent=1)
for seed in (0, 1, 2):
   rmse, open_error, flagged = outcome(random_manifest, seed)
   print(f"init 'random', seed {seed}: weight RMSE {rmse:.4f}, finger error {open_error:.4f} rad, "
         f"diagnostics {'flagged' if flagged else 'clean'}")
sys.exit(1 if failures else 0)
