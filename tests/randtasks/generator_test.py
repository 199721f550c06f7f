#!/usr/bin/env python3
"""Tests of the random-task generator (tools/randtasks/generate_task.py) on seeds 0-19: every task
keeps the ranges issue 14 sets, sets no training option, validates with `segue validate`, keeps its
goals inside the reach, is made the same way twice, and its demonstration follows the generating
profile (the realised blended target is the profile's).

usage: generator_test.py --segue PATH --work DIR
"""
import argparse
import filecmp
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "..", "tools", "randtasks")
sys.path.insert(0, TOOLS)
import run_benchmark  # noqa: E402

SEEDS = [int(s) for s in os.environ.get("SEEDS", "").split()] or range(20)
# The robot follows the blend up to the linearised kinematics and the velocity limits (seeds 0-19:
# at most 0.70 % of the reach after the first 10 steps).
DEMO_BLEND_MAX_PCT = 1.0


def check_seed(seed, segue, work):
   fails = []
   d = os.path.join(work, f"seed_{seed}")
   gen = [sys.executable, os.path.join(TOOLS, "generate_task.py"), str(seed)]
   for out in (d, d + "_again"):
      r = subprocess.run(gen + [out, "--segue", segue], capture_output=True, text=True)
      if r.returncode:
         return [f"generate failed: {r.stderr.strip()}"]
   files = sorted(os.listdir(d))
   _, mismatch, errors = filecmp.cmpfiles(d, d + "_again", files, shallow=False)
   if mismatch or errors:
      fails.append(f"not deterministic: {mismatch + errors}")
   truth = json.load(open(os.path.join(d, "truth.json")))
   robot = json.load(open(os.path.join(d, "robot.json")))
   skills = truth["skills"]
   true_skills = [s for s in skills if s["segments"]]
   distractors = [s for s in skills if not s["segments"]]
   handovers = sum(len(p) for p in truth["handovers"].values())
   ranges = [("arm joints", truth["arm_joints"], 3, 10), ("finger joints", truth["fingers"], 0, 2),
             ("true skills", len(true_skills), 2, 6), ("distractors", len(distractors), 0, 2),
             ("hand-overs", handovers, 1, 5)]
   for what, v, lo, hi in ranges:
      if not lo <= v <= hi:
         fails.append(f"{what} {v} not in [{lo}, {hi}]")
   if truth["demonstrations"] not in (1, 3):
      fails.append(f"{truth['demonstrations']} demonstrations")
   true_quantities = {q for s in true_skills for q in quantities_of(s)}
   sharing = sum(1 for s in distractors if quantities_of(s) & true_quantities)
   if 2 * sharing < len(distractors):
      fails.append(f"only {sharing} of {len(distractors)} distractors share a quantity")
   for wt in ("diagonal", "full"):
      m = json.load(open(os.path.join(d, f"task_{wt}.json")))
      extra = set(m["training"]) - {"demonstrations", "columns"}
      if extra:
         fails.append(f"task_{wt}.json sets training options {sorted(extra)}")
      if m["weights"] != {"type": wt}:
         fails.append(f"task_{wt}.json: weights {m['weights']}")
      r = subprocess.run([segue, "validate", os.path.join(d, f"task_{wt}.json"), "--json"],
                         capture_output=True, text=True)
      if r.returncode:
         fails.append(f"task_{wt}.json does not validate: {r.stderr.strip()}")
   for s in skills:
      if s["kind"] in ("both", "position", "elbow") and math.hypot(*s["goal"]) > 0.85 * truth["reach"]:
         fails.append(f"{s['name']}: goal {s['goal']} beyond 0.85 of the reach {truth['reach']}")
   profile = run_benchmark.read_csv(os.path.join(d, "profile.csv"))
   for k in range(len(profile["s"])):
      for group in ("wrist", "fingers"):
         total = sum(profile["w_" + s["name"]][k] for s in skills if s["group"] == group)
         if any(s["group"] == group for s in skills) and abs(total - 1.0) > 1e-6:
            fails.append(f"profile row {k}: group {group} sums to {total}")
            break
   for p in (p for g in truth["handovers"].values() for p in g):
      if not 0.03 <= p <= 0.97:
         fails.append(f"hand-over at {p}")
   demo = run_benchmark.read_csv(os.path.join(d, "demo_0.csv"))
   q0 = json.load(open(os.path.join(d, "setup_0.json")))["q0"]
   blend = run_benchmark.demo_blend_pct(demo, truth, profile, run_benchmark.forward(robot, q0))
   if blend > DEMO_BLEND_MAX_PCT:
      fails.append(f"demonstration's blended target {blend:.2f} % of the reach from the profile's")
   return fails


def quantities_of(skill):
   return {"both": {"wrist.position", "wrist.orientation"}, "position": {"wrist.position"},
           "fingers": {"fingers.joints"}, "elbow": {"elbow.position"}}[skill["kind"]]


def main():
   ap = argparse.ArgumentParser()
   ap.add_argument("--segue", required=True)
   ap.add_argument("--work", required=True)
   a = ap.parse_args()
   os.makedirs(a.work, exist_ok=True)
   failed = 0
   for seed in SEEDS:
      fails = check_seed(seed, a.segue, a.work)
      for f in fails:
         print(f"seed {seed}: {f}")
      failed += bool(fails)
   # Over the seeds, every channel subset the bundled plugins allow occurs, and so do hand-overs
   # next to s = 0 and s = 1.
   kinds, edges = set(), set()
   for seed in SEEDS:
      truth = json.load(open(os.path.join(a.work, f"seed_{seed}", "truth.json")))
      kinds |= {s["kind"] for s in truth["skills"]}
      for p in (p for g in truth["handovers"].values() for p in g):
         edges |= {"s=0"} if p < 0.1 else {"s=1"} if p > 0.9 else set()
   for want in ("both", "position", "fingers", "elbow"):
      if want not in kinds:
         print(f"no task of seeds 0-19 has a skill of kind {want}")
         failed += 1
   if edges != {"s=0", "s=1"}:
      print(f"hand-overs next to the ends of the phase: only {sorted(edges)}")
      failed += 1
   print("ok" if not failed else f"{failed} failures")
   sys.exit(1 if failed else 0)


if __name__ == "__main__":
   main()
