#!/usr/bin/env python3
"""Runner of the random-task benchmark (issue 14): for each seed, generates the task
(generate_task.py), trains diagonal and full W with `segue train` (the manifest's default training
settings), replays every demonstrated set-up with `segue run`, and measures the model against the
generating profile. Writes OUT/seed_<N>/result.json, OUT/results.json and OUT/results.md; one training
at a time. Metrics and targets: tools/README.md ("Random tasks").

usage: run_benchmark.py FIRST LAST OUT [--segue PATH] [--check]
  --check   exit 1 unless every seed meets the per-seed targets (the ctest `randtasks`)
"""
import argparse
import bisect
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# Targets (issue 14). Per seed: diagonal recovered = weight RMSE ≤ 0.05 and replay ≤ 2 % of the
# reach; full recovered = blended-target RMSE ≤ 5 % of the reach and replay ≤ 2 %; distractors'
# largest diagonal weight over the run ≤ 0.05.
WEIGHT_RMSE_MAX = 0.05
REPLAY_MAX_PCT = 2.0
BLEND_MAX_PCT = 5.0
DISTRACTOR_MAX = 0.05
GAIN = 0.05  # the execution gain K the generated manifests use (the default)


def read_csv(path):
   with open(path) as fh:
      rows = list(csv.reader(fh))
   header = rows[0]
   cols = {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(header)}
   return cols


def interp(xs, ys, x):
   i = min(max(bisect.bisect_right(xs, x), 1), len(xs) - 1)
   a = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
   return (1 - a) * ys[i - 1] + a * ys[i]


def run(cmd):
   r = subprocess.run(cmd, capture_output=True, text=True)
   return r.returncode, r.stdout, r.stderr.strip()


def position_columns(cols, demo):
   return (cols["x"], cols["y"]) if demo else (cols["wrist.position[0]"], cols["wrist.position[1]"])


def path_error_pct(run_cols, demo_cols, reach):
   """RMSE over steps of the wrist distance between the replay and the demonstration, % of reach."""
   rx, ry = position_columns(run_cols, False)
   dx, dy = position_columns(demo_cols, True)
   n = min(len(rx), len(dx))
   se = sum((rx[t] - dx[t]) ** 2 + (ry[t] - dy[t]) ** 2 for t in range(n)) / n
   return 100.0 * math.sqrt(se) / reach


def true_target(truth, profile, s):
   """The generating profile's blended wrist target at phase s: Σ w_k g_k / Σ w_k over the skills
   that bind wrist.position (each skill's desired point is its goal: gain 1), None when Σ w_k ≈ 0."""
   num_x = num_y = den = 0.0
   for sk in truth["skills"]:
      if sk["kind"] in ("both", "position"):
         w = interp(profile["s"], profile["w_" + sk["name"]], s)
         num_x += w * sk["goal"][0]
         num_y += w * sk["goal"][1]
         den += w
   return None if den < 1e-6 else (num_x / den, num_y / den)


def blend_error_pct(cols, phase, truth, profile, q0_position, demo):
   """RMSE of the realised blended wrist target y + Δy / K (the executor moves the fraction K of the
   way to the blend's target each step) against the generating one, % of the reach."""
   x, y = position_columns(cols, demo)
   se, n = 0.0, 0
   prev = q0_position
   for t in range(len(x)):
      target = true_target(truth, profile, phase[t])
      if target is not None:
         tx = prev[0] + (x[t] - prev[0]) / GAIN
         ty = prev[1] + (y[t] - prev[1]) / GAIN
         se += (tx - target[0]) ** 2 + (ty - target[1]) ** 2
         n += 1
      prev = (x[t], y[t])
   return 100.0 * math.sqrt(se / max(n, 1)) / truth["reach"]


def weight_stats(cols, truth, profile):
   names = [s["name"] for s in truth["skills"]]
   se, n = 0.0, 0
   for t, s in enumerate(cols["phase"]):
      for name in names:
         se += (cols["w_" + name][t] - interp(profile["s"], profile["w_" + name], s)) ** 2
         n += 1
   per_skill_max = {name: max(cols["w_" + name]) for name in names}
   distractor = max((per_skill_max[d] for d in truth["distractors"]), default=None)
   return math.sqrt(se / n), distractor


def forward(robot, q):
   lengths = robot["joints"][0]["lengths"]
   x = y = th = 0.0
   for l, a in zip(lengths, q):
      th += a
      x += l * math.cos(th)
      y += l * math.sin(th)
   return x, y


def measure_seed(seed, out, segue):
   d = os.path.join(out, f"seed_{seed}")
   res = {"seed": seed}
   code, _, err = run([sys.executable, os.path.join(HERE, "generate_task.py"), str(seed), d, "--segue", segue])
   if code:
      res["error"] = err
      return res
   truth = json.load(open(os.path.join(d, "truth.json")))
   robot = json.load(open(os.path.join(d, "robot.json")))
   profile = read_csv(os.path.join(d, "profile.csv"))
   reach = truth["reach"]
   res.update({"arm_joints": truth["arm_joints"], "fingers": truth["fingers"], "skills": len(truth["skills"]),
               "distractors": len(truth["distractors"]), "demonstrations": truth["demonstrations"],
               "handovers": sorted(round(p, 3) for g in truth["handovers"].values() for p in g),
               "channels": "".join({"both": "B", "position": "P", "fingers": "F", "elbow": "E"}[s["kind"]]
                                   for s in truth["skills"])})
   setups = [os.path.join(d, f"setup_{k}.json") for k in range(truth["demonstrations"])]
   demos = [read_csv(os.path.join(d, f"demo_{k}.csv")) for k in range(truth["demonstrations"])]
   q0s = [json.load(open(p))["q0"] for p in setups]
   # The generator's own consistency: the demonstration's realised target is the generating one.
   res["demo_blend_pct"] = blend_error_pct(demos[0], demos[0]["s"], truth, profile,
                                           forward(robot, q0s[0]), True)
   for wt in ("diagonal", "full"):
      manifest = os.path.join(d, f"task_{wt}.json")
      model = os.path.join(d, f"{wt}.model.json")
      code, stdout, err = run([segue, "train", manifest, "-o", model, "--json", "--quiet"])
      if code:
         res[wt] = {"error": f"train exit {code}: {err}"}
         continue
      train = json.loads(stdout)
      r = {"train_seconds": train["train_seconds"], "final_loss": train["final_loss"], "loss": train["loss"],
           "replay_pct": 0.0, "run_status": []}
      for k, setup in enumerate(setups):
         rdir = os.path.join(d, f"run_{wt}_{k}")
         code, _, err = run([segue, "run", manifest, "--model", model, "-o", rdir, "--variables", setup,
                             "--quiet"])
         r["run_status"].append(code)
         if not os.path.exists(os.path.join(rdir, "trajectory.csv")):
            r["error"] = f"run exit {code}: {err}"
            break
         cols = read_csv(os.path.join(rdir, "trajectory.csv"))
         r["replay_pct"] = max(r["replay_pct"], path_error_pct(cols, demos[k], reach))
         if k == 0:
            r["weight_rmse"], r["distractor_max"] = weight_stats(cols, truth, profile)
            r["blend_pct"] = blend_error_pct(cols, cols["phase"], truth, profile, forward(robot, q0s[0]), False)
      res[wt] = r
   return res


def verdict(res):
   """The per-seed failures against the targets (empty: the seed passes)."""
   fails = []
   if "error" in res:
      return ["generate: " + res["error"]]
   dg, fu = res.get("diagonal", {}), res.get("full", {})
   for name, r in (("diagonal", dg), ("full", fu)):
      if "error" in r:
         fails.append(f"{name}: {r['error']}")
   if "weight_rmse" in dg:
      if dg["weight_rmse"] > WEIGHT_RMSE_MAX:
         fails.append(f"diagonal weight RMSE {dg['weight_rmse']:.3f} > {WEIGHT_RMSE_MAX}")
      if dg["replay_pct"] > REPLAY_MAX_PCT:
         fails.append(f"diagonal replay {dg['replay_pct']:.2f} % > {REPLAY_MAX_PCT} %")
      if dg["distractor_max"] is not None and dg["distractor_max"] > DISTRACTOR_MAX:
         fails.append(f"distractor weight {dg['distractor_max']:.3f} > {DISTRACTOR_MAX}")
   if "blend_pct" in fu:
      if fu["blend_pct"] > BLEND_MAX_PCT:
         fails.append(f"full blended target {fu['blend_pct']:.2f} % > {BLEND_MAX_PCT} %")
      if fu["replay_pct"] > REPLAY_MAX_PCT:
         fails.append(f"full replay {fu['replay_pct']:.2f} % > {REPLAY_MAX_PCT} %")
   return fails


def fmt(v, spec):
   return "—" if v is None else format(v, spec)


def table(results):
   lines = ["| seed | arm | fingers | skills (channels) | demos | hand-overs | diag w RMSE | diag replay % | "
            "diag blend % | distractor max | diag s | full blend % | full replay % | full s | verdict |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
   for res in results:
      dg, fu = res.get("diagonal", {}), res.get("full", {})
      fails = verdict(res)
      lines.append(
          f"| {res['seed']} | {res.get('arm_joints', '—')} | {res.get('fingers', '—')} | "
          f"{res.get('skills', '—')} ({res.get('channels', '')}) | {res.get('demonstrations', '—')} | "
          f"{', '.join(str(p) for p in res.get('handovers', []))} | "
          f"{fmt(dg.get('weight_rmse'), '.3f')} | {fmt(dg.get('replay_pct'), '.2f')} | "
          f"{fmt(dg.get('blend_pct'), '.2f')} | {fmt(dg.get('distractor_max'), '.3f')} | "
          f"{fmt(dg.get('train_seconds'), '.1f')} | {fmt(fu.get('blend_pct'), '.2f')} | "
          f"{fmt(fu.get('replay_pct'), '.2f')} | {fmt(fu.get('train_seconds'), '.1f')} | "
          f"{'ok' if not fails else '; '.join(fails)} |")
   return "\n".join(lines) + "\n"


def summary(results):
   n = len(results)
   def rate(pred):
      return sum(1 for r in results if pred(r)), n
   diag_ok = rate(lambda r: "weight_rmse" in r.get("diagonal", {}) and
                  r["diagonal"]["weight_rmse"] <= WEIGHT_RMSE_MAX and r["diagonal"]["replay_pct"] <= REPLAY_MAX_PCT)
   full_ok = rate(lambda r: "blend_pct" in r.get("full", {}) and
                  r["full"]["blend_pct"] <= BLEND_MAX_PCT and r["full"]["replay_pct"] <= REPLAY_MAX_PCT)
   with_d = [r for r in results if r.get("distractors")]
   dis_ok = sum(1 for r in with_d if (r.get("diagonal", {}).get("distractor_max") or 1.0) <= DISTRACTOR_MAX)
   return {"seeds": n, "diagonal_recovered": diag_ok[0], "full_recovered": full_ok[0],
           "tasks_with_distractors": len(with_d), "distractors_ok": dis_ok,
           "passing": sum(1 for r in results if not verdict(r))}


def main():
   ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
   ap.add_argument("first", type=int)
   ap.add_argument("last", type=int)
   ap.add_argument("out")
   ap.add_argument("--segue", default=os.environ.get("SEGUE", "segue"))
   ap.add_argument("--check", action="store_true")
   a = ap.parse_args()
   os.makedirs(a.out, exist_ok=True)
   results = []
   for seed in range(a.first, a.last + 1):
      res = measure_seed(seed, a.out, a.segue)
      res["verdict"] = verdict(res)
      with open(os.path.join(a.out, f"seed_{seed}", "result.json") if "arm_joints" in res
                else os.path.join(a.out, f"seed_{seed}.error.json"), "w") as fh:
         json.dump(res, fh, indent=1)
      results.append(res)
      print(f"seed {seed}: {'ok' if not res['verdict'] else '; '.join(res['verdict'])}", flush=True)
   s = summary(results)
   with open(os.path.join(a.out, "results.json"), "w") as fh:
      json.dump({"summary": s, "seeds": results}, fh, indent=1)
   with open(os.path.join(a.out, "results.md"), "w") as fh:
      fh.write(table(results))
      fh.write(f"\ndiagonal recovered {s['diagonal_recovered']}/{s['seeds']}, full recovered "
               f"{s['full_recovered']}/{s['seeds']}, distractors ≤ {DISTRACTOR_MAX} in "
               f"{s['distractors_ok']}/{s['tasks_with_distractors']} tasks with distractors\n")
   print(json.dumps(s))
   if a.check and s["passing"] != s["seeds"]:
      sys.exit(1)


if __name__ == "__main__":
   main()
