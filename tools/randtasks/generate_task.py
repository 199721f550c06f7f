#!/usr/bin/env python3
"""Random-task generator of the random-task benchmark (issue 14): for a seed, writes a complete task
into a folder — robot.json, task_diagonal.json, task_full.json, profile.csv (the generating weight
profile), setup_<k>.json, demo_<k>.csv (made by `segue generate`) and truth.json (what the benchmark
compares against). Standard library only. The parameters below are frozen: they were committed before
anything was measured or tuned on them (tools/README.md describes the generator).

usage: generate_task.py SEED OUT_DIR [--segue PATH]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys

# --- Frozen parameters -------------------------------------------------------------------------
ARM_JOINTS = (3, 10)          # planar arm joints, inclusive
LINK_LENGTH = (0.1, 0.5)      # each arm link [m], uniform
INNER_HOLE_MAX = 0.15         # resample lengths until the unreachable disc's radius ≤ this × reach
FINGER_JOINTS = (0, 2)        # finger joints (one finger chain on the wrist), inclusive
FINGER_LENGTH = (0.03, 0.1)
FINGER_OPEN, FINGER_CLOSE = 0.3, -0.6   # finger targets [rad] (each finger joint)
HANDOVERS = (1, 5)            # hand-overs over all softmax groups, inclusive
TRUE_SKILLS = (2, 6)          # skills with non-zero true weight, inclusive
DISTRACTORS = (0, 2)          # skills with true weight 0, inclusive
DEMOS = (1, 3)                # one or three demonstrations
GOAL_RADIUS = (0.4, 0.8)      # position goals at this fraction of the reach
GOAL_TURN = (20.0, 90.0)      # [deg] polar angle between consecutive wrist goals (random sign)
GOAL_ORIENTATION = 60.0       # [deg] an orientation goal is the goal's polar angle ± this
P_BOTH = 0.5                  # probability that a true wrist skill binds position and orientation
BLEND_WIDTH = 0.05            # a hand-over is a smoothstep over this phase width
HANDOVER_PHASE = (0.03, 0.97) # centres of hand-overs (so s = 0 and s = 1 are never mid-blend)
P_EDGE = 0.3                  # probability of a hand-over within 0.07 of s = 0 (and, apart, of s = 1)
MIN_GAP = 0.12                # between consecutive hand-over centres of one group
Q0_SPREAD = 0.6               # q0 of the arm joints: U(-this, this) rad, the base joint any angle
SETUP_SPREAD = 0.15           # demonstrations 1 and 2 start at q0 + U(-this, this) per arm joint
JOINT_LIMIT = 6.0             # ±rad, every joint (the wrist goals stay within ±2.5 rad of
                              # the start's polar angle)
VELOCITY_LIMIT = 30.0         # rad/s
PROFILE_ROWS = 401            # rows of profile.csv (s = i / 400)
STEPS = 400                   # execution steps (the default), written so the runner knows it


def smoothstep(x):
   x = min(1.0, max(0.0, x))
   return x * x * (3.0 - 2.0 * x)


def handover_phases(rng, count):
   """Sorted hand-over centres, at least MIN_GAP apart, sometimes next to s = 0 or s = 1."""
   lo, hi = HANDOVER_PHASE
   for _ in range(1000):
      phases = [rng.uniform(lo, hi) for _ in range(count)]
      if count and rng.random() < P_EDGE:
         phases[0] = rng.uniform(lo, 0.07)
      if count >= 2 and rng.random() < P_EDGE:
         phases[-1] = rng.uniform(0.93, hi)
      phases.sort()
      if all(b - a >= MIN_GAP for a, b in zip(phases, phases[1:])):
         return phases
   raise RuntimeError("no hand-over phases found")


def segment_weights(s, phases):
   """Weights of the segments 0..len(phases) of one group at phase s (a partition of unity)."""
   w = [0.0] * (len(phases) + 1)
   w[0] = 1.0
   for k, p in enumerate(phases):
      a = smoothstep((s - (p - BLEND_WIDTH / 2)) / BLEND_WIDTH)
      carried = sum(w[: k + 1])
      for j in range(k + 1):
         w[j] *= 1.0 - a
      w[k + 1] = carried * a
   return w


def forward(lengths, q):
   x = y = th = 0.0
   for l, a in zip(lengths, q):
      th += a
      x += l * math.cos(th)
      y += l * math.sin(th)
   return x, y, th


def make_task(seed):
   rng = random.Random(seed)
   n = rng.randint(*ARM_JOINTS)
   while True:
      lengths = [round(rng.uniform(*LINK_LENGTH), 4) for _ in range(n)]
      reach = sum(lengths)
      if 2 * max(lengths) - reach <= INNER_HOLE_MAX * reach:
         break
   f = rng.randint(*FINGER_JOINTS)
   finger_lengths = [round(rng.uniform(*FINGER_LENGTH), 4) for _ in range(f)]

   # Hand-overs and true skills per group: the wrist group has one skill per segment; the finger
   # group alternates close and open (two skills, or one when it never hands over).
   while True:
      handovers = rng.randint(*HANDOVERS)
      h_fingers = rng.randint(0, min(2, handovers)) if f else 0
      h_wrist = handovers - h_fingers
      true_count = (h_wrist + 1) + ((2 if h_fingers else 1) if f else 0)
      if TRUE_SKILLS[0] <= true_count <= TRUE_SKILLS[1]:
         break
   n_distractors = rng.randint(*DISTRACTORS)
   n_demos = rng.choice(DEMOS)

   q0 = [rng.uniform(-math.pi, math.pi)] + [rng.uniform(-Q0_SPREAD, Q0_SPREAD) for _ in range(n - 1)]
   x0, y0, _ = forward(lengths, q0)
   angle = math.atan2(y0, x0)

   skills = []  # dicts: name, kind (both|position|fingers|elbow), goal/orientation/target, segments
   start_angle = angle
   def position_goal():
      nonlocal angle
      turn = math.radians(rng.uniform(*GOAL_TURN)) * rng.choice((-1, 1))
      if abs(angle + turn - start_angle) > 2.5:
         turn = -turn
      angle += turn
      r = rng.uniform(*GOAL_RADIUS) * reach
      return [round(r * math.cos(angle), 4), round(r * math.sin(angle), 4)], angle
   for k in range(h_wrist + 1):
      goal, a = position_goal()
      kind = "both" if rng.random() < P_BOTH else "position"
      skill = {"name": f"reach{k}", "kind": kind, "goal": goal, "group": "wrist"}
      if kind == "both":
         o = a + math.radians(rng.uniform(-GOAL_ORIENTATION, GOAL_ORIENTATION))
         skill["orientation"] = [round(math.cos(o), 6), round(math.sin(o), 6)]
         norm = math.hypot(*skill["orientation"])
         skill["orientation"] = [v / norm for v in skill["orientation"]]
      skills.append(skill)
   if f:
      first = rng.choice(("close", "open"))
      order = [first, "open" if first == "close" else "close"][: 2 if h_fingers else 1]
      for name in order:
         skills.append({"name": name, "kind": "fingers", "group": "fingers",
                        "target": [FINGER_CLOSE if name == "close" else FINGER_OPEN] * f,
                        "segments": [j for j in range(h_fingers + 1) if order[j % len(order)] == name]})
   for k in range(h_wrist + 1):
      skills[k]["segments"] = [k]

   # Distractors: the first always shares a quantity with a true skill; the second may bind a
   # quantity of its own (an elbow point, in the wrist's softmax group so that weight 0 is possible).
   kinds = ["both", "position"] + (["fingers"] if f else [])
   for d in range(n_distractors):
      kind = rng.choice(kinds + (["elbow"] if d == 1 else []))
      skill = {"name": f"distractor{d}", "kind": kind, "segments": [],
               "group": "fingers" if kind == "fingers" else "wrist"}
      if kind in ("both", "position"):
         skill["goal"], a = position_goal()
         if kind == "both":
            o = a + math.radians(rng.uniform(-GOAL_ORIENTATION, GOAL_ORIENTATION))
            skill["orientation"] = [math.cos(o), math.sin(o)]
      elif kind == "fingers":
         skill["target"] = [round(rng.uniform(FINGER_CLOSE, FINGER_OPEN), 4) for _ in range(f)]
      else:
         r = rng.uniform(0.2, 0.5) * reach
         a = rng.uniform(-math.pi, math.pi)
         skill["goal"] = [round(r * math.cos(a), 4), round(r * math.sin(a), 4)]
      skills.append(skill)

   phases = {"wrist": handover_phases(rng, h_wrist), "fingers": handover_phases(rng, h_fingers)}
   # The fingers start half-way, so that the first finger skill moves them whichever it is.
   setups = [q0 + [(FINGER_OPEN + FINGER_CLOSE) / 2] * f]
   for _ in range(n_demos - 1):
      q = [a + rng.uniform(-SETUP_SPREAD, SETUP_SPREAD) for a in q0]
      setups.append(q + setups[0][n:])
   return {"seed": seed, "lengths": lengths, "reach": reach, "finger_lengths": finger_lengths,
           "skills": skills, "phases": phases, "setups": setups, "arm_joints": n, "fingers": f}


def robot_json(t):
   n, f = t["arm_joints"], t["fingers"]
   joints = [{"chain": "arm", "lengths": t["lengths"]}]
   if f:
      joints.append({"chain": "f", "lengths": t["finger_lengths"], "parent": f"arm{n - 1}"})
   return {"type": "planar", "name": f"random task {t['seed']}: {n}-joint planar arm, {f} finger joints",
           "limits": JOINT_LIMIT, "velocity_limit": VELOCITY_LIMIT, "joints": joints,
           "frames": {"wrist": f"arm{n - 1}", "elbow": f"arm{max(0, n // 2 - 1)}"}}


def manifest(t, weights_type):
   f = t["fingers"]
   quantities, columns = {}, {"phase": "s"}
   def need(name):
      if name in quantities:
         return
      spec = {"wrist.position": ({"geometry": "euclidean", "dim": 2, "robot": {"position": "wrist"}},
                                 ["x", "y"]),
              "wrist.orientation": ({"geometry": "unit_vector", "dim": 2,
                                     "robot": {"orientation": "wrist"}}, ["ori_x", "ori_y"]),
              "elbow.position": ({"geometry": "euclidean", "dim": 2, "robot": {"position": "elbow"}},
                                 ["elbow_x", "elbow_y"]),
              "fingers.joints": ({"geometry": "euclidean", "dim": f,
                                  "robot": {"joints": [f"f{j}" for j in range(f)]}},
                                 [f"q_f{j}" for j in range(f)])}[name]
      quantities[name], columns[name] = spec
   skills = []
   for s in t["skills"]:
      group = 0 if s["group"] == "wrist" else 1
      if s["kind"] == "both":
         need("wrist.position"); need("wrist.orientation")
         entry = {"plugin": "segue.ds_linear",
                  "config": {"attractor": s["goal"], "orientation": s["orientation"]},
                  "bind": {"position": "wrist.position", "orientation": "wrist.orientation"}}
      elif s["kind"] in ("position", "elbow"):
         # segue.gripper as a point attractor: desired = target, one euclidean channel (the only
         # bundled way to bind a position without an orientation).
         q = "wrist.position" if s["kind"] == "position" else "elbow.position"
         need(q)
         entry = {"plugin": "segue.gripper", "config": {"targets": {"goal": s["goal"]}, "target": "goal"},
                  "bind": {"joints": q}}
      else:
         need("fingers.joints")
         entry = {"plugin": "segue.gripper", "config": {"targets": {"goal": s["target"]}, "target": "goal"},
                  "bind": {"joints": "fingers.joints"}}
      skills.append({"name": s["name"], **entry, "group": group})
   demos = [{"file": f"demo_{k}.csv", "variables": f"setup_{k}.json"} for k in range(len(t["setups"]))]
   return {
       "format": "segue.task", "version": 1,
       "name": f"random task {t['seed']} ({weights_type} W)",
       "description": "generated by tools/randtasks/generate_task.py; no training options on purpose",
       "variables": {"q0": t["setups"][0]},
       "robot": "robot.json",
       "quantities": quantities,
       "skills": skills,
       "weights": {"type": weights_type},
       "training": {"demonstrations": demos, "columns": columns},
       "execution": {"steps": STEPS, "q0": "$q0"},
   }


def profile(t):
   """Rows (s, {skill: weight}) of the generating profile."""
   rows = []
   for i in range(PROFILE_ROWS):
      s = i / (PROFILE_ROWS - 1)
      w = {}
      for group in ("wrist", "fingers"):
         seg = segment_weights(s, t["phases"][group])
         for sk in t["skills"]:
            if sk["group"] == group:
               w[sk["name"]] = sum(seg[j] for j in sk["segments"]) if sk["segments"] else 0.0
      rows.append((s, w))
   return rows


def write(path, text):
   with open(path, "w") as fh:
      fh.write(text)


def write_task(t, out, segue, seed_label=None):
   """Writes task t (as make_task returns it) into out and generates its demonstrations."""
   label = t["seed"] if seed_label is None else seed_label
   os.makedirs(out, exist_ok=True)
   write(os.path.join(out, "robot.json"), json.dumps(robot_json(t), indent=1) + "\n")
   for wt in ("diagonal", "full"):
      write(os.path.join(out, f"task_{wt}.json"), json.dumps(manifest(t, wt), indent=1) + "\n")
   rows = profile(t)
   names = [s["name"] for s in t["skills"]]
   write(os.path.join(out, "profile.csv"),
         "s," + ",".join("w_" + n for n in names) + "\n" +
         "".join(f"{s:.6f}," + ",".join(f"{w[n]:.9f}" for n in names) + "\n" for s, w in rows))
   for k, q in enumerate(t["setups"]):
      write(os.path.join(out, f"setup_{k}.json"), json.dumps({"q0": q}) + "\n")
   truth = {"seed": t["seed"], "reach": t["reach"], "arm_joints": t["arm_joints"], "fingers": t["fingers"],
            "skills": [{k: v for k, v in s.items()} for s in t["skills"]],
            "distractors": [s["name"] for s in t["skills"] if not s["segments"]],
            "handovers": t["phases"], "demonstrations": len(t["setups"])}
   write(os.path.join(out, "truth.json"), json.dumps(truth, indent=1) + "\n")
   for k in range(len(t["setups"])):
      r = subprocess.run([segue, "generate", os.path.join(out, "task_diagonal.json"), "--profile",
                          os.path.join(out, "profile.csv"), "-o", os.path.join(out, f"demo_{k}.csv"),
                          "--variables", os.path.join(out, f"setup_{k}.json"), "--quiet"],
                         capture_output=True, text=True)
      if r.returncode != 0:
         sys.exit(f"generate_task.py: seed {label}: segue generate failed ({r.returncode}): "
                  f"{r.stderr.strip()}")


def main():
   ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
   ap.add_argument("seed", type=int)
   ap.add_argument("out")
   ap.add_argument("--segue", default=os.environ.get("SEGUE", "segue"))
   a = ap.parse_args()
   write_task(make_task(a.seed), a.out, a.segue)


if __name__ == "__main__":
   main()
