#!/usr/bin/env python3
"""Runner of the random-task benchmark (issue 14): for each seed, generates the task
(generate_task.py), trains diagonal and full W with `segue train` (the manifest's default training
settings), replays every demonstrated set-up with `segue run`, and measures the model against the
generating profile. Writes OUT/seed_<N>/result.json, OUT/results.json and OUT/results.md; one training
at a time. Metrics and targets: tools/README.md ("Random tasks").

usage: run_benchmark.py FIRST LAST OUT [--segue PATH] [--check] [--check-diagnostics] [--reuse]
  --check   exit 1 unless every seed meets the per-seed targets (the ctest `randtasks`)
  --check-diagnostics  exit 1 unless `segue train`'s diagnostics flag the diagonal model of exactly
            the seeds whose diagonal model is not recovered
  --reuse   measure again from what OUT holds (tasks, models, runs) without training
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
START_STEPS = 10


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


def other_errors(run_cols, demo_cols, fingers):
   """Reported, not gated: the RMSE of the wrist angle [deg] (when the task has one) and of the
   finger joints [rad] (when it has fingers) between the replay and the demonstration."""
   out = {}
   if "ori_x" in demo_cols:
      n = min(len(run_cols["wrist.orientation[0]"]), len(demo_cols["ori_x"]))
      se = 0.0
      for t in range(n):
         a = math.atan2(run_cols["wrist.orientation[1]"][t], run_cols["wrist.orientation[0]"][t])
         b = math.atan2(demo_cols["ori_y"][t], demo_cols["ori_x"][t])
         se += (math.remainder(a - b, 2 * math.pi)) ** 2
      out["orientation_deg"] = math.degrees(math.sqrt(se / n))
   if fingers:
      n = min(len(run_cols["q_f0"]), len(demo_cols["q_f0"]))
      se = sum((run_cols[f"q_f{j}"][t] - demo_cols[f"q_f{j}"][t]) ** 2 for t in range(n) for j in range(fingers))
      out["fingers_rad"] = math.sqrt(se / (n * fingers))
   return out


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


def realised_targets(cols, q0_position, demo):
   """The realised blended wrist target of each step, y_{t-1} + (y_t - y_{t-1}) / K: the executor
   moves the fraction K of the way to the blend's target per step (up to the linearisation of the
   kinematics and the joint limits, which the demonstration and the replay share)."""
   x, y = position_columns(cols, demo)
   prev, out = q0_position, []
   for t in range(len(x)):
      out.append((prev[0] + (x[t] - prev[0]) / GAIN, prev[1] + (y[t] - prev[1]) / GAIN))
      prev = (x[t], y[t])
   return out


def rms_distance_pct(a, b, reach, skip=0):
   n = min(len(a), len(b))
   se = sum((a[t][0] - b[t][0]) ** 2 + (a[t][1] - b[t][1]) ** 2 for t in range(skip, n))
   return 100.0 * math.sqrt(se / max(n - skip, 1)) / reach


def demo_blend_pct(demo, truth, profile, q0_position):
   """The generator's consistency: the demonstration's realised target against the profile's
   Σ w_k g_k / Σ w_k, after the first START_STEPS steps (whose large steps the linearised
   kinematics follow least well), % of the reach."""
   real = realised_targets(demo, q0_position, True)
   want = [true_target(truth, profile, s) for s in demo["s"]]
   pairs = [(r, w) for r, w in zip(real[START_STEPS:], want[START_STEPS:]) if w is not None]
   return rms_distance_pct([p[0] for p in pairs], [p[1] for p in pairs], truth["reach"])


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


def failure_class(cols, truth, profile):
   """A heuristic label of where a diagonal model's weight went wrong: the skill holding the most
   weight it should not (mean over the run of max(0, w - w_true)) against the one missing the most
   (mean of max(0, w_true - w)); their channel sets name the class."""
   excess, deficit = {}, {}
   for sk in truth["skills"]:
      w, name = cols["w_" + sk["name"]], sk["name"]
      true = [interp(profile["s"], profile["w_" + name], s) for s in cols["phase"]]
      excess[name] = sum(max(0.0, a - b) for a, b in zip(w, true)) / len(w)
      deficit[name] = sum(max(0.0, b - a) for a, b in zip(w, true)) / len(w)
   captor = max(excess, key=excess.get)
   loser = max(deficit, key=deficit.get)
   kinds = {sk["name"]: sk["kind"] for sk in truth["skills"]}
   channels = {"both": "position+orientation", "position": "position", "elbow": "elbow position",
               "fingers": "fingers"}
   if captor in truth["distractors"]:
      label = f"distractor ({channels[kinds[captor]]}) takes weight from {loser} ({channels[kinds[loser]]})"
   elif kinds[captor] != kinds[loser]:
      label = (f"{channels[kinds[captor]]} skill {captor} takes the weight of {channels[kinds[loser]]} "
               f"skill {loser}")
   else:
      label = f"{captor} keeps the weight of {loser} (same channels: a local minimum)"
   return {"label": label, "captor": captor, "captor_excess": excess[captor], "loser": loser,
           "loser_deficit": deficit[loser]}


def forward(robot, q):
   lengths = robot["joints"][0]["lengths"]
   x = y = th = 0.0
   for l, a in zip(lengths, q):
      th += a
      x += l * math.cos(th)
      y += l * math.sin(th)
   return x, y


def measure_seed(seed, out, segue, reuse=False):
   d = os.path.join(out, f"seed_{seed}")
   res = {"seed": seed}
   if reuse and os.path.exists(os.path.join(d, "truth.json")):
      code = 0
   else:
      code, _, err = run([sys.executable, os.path.join(HERE, "generate_task.py"), str(seed), d, "--segue",
                          segue])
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
   res["demo_blend_pct"] = demo_blend_pct(demos[0], truth, profile, forward(robot, q0s[0]))
   demo_targets = realised_targets(demos[0], forward(robot, q0s[0]), True)
   for wt in ("diagonal", "full"):
      manifest = os.path.join(d, f"task_{wt}.json")
      model = os.path.join(d, f"{wt}.model.json")
      train_json = os.path.join(d, f"{wt}.train.json")
      if reuse and os.path.exists(train_json):
         code, stdout, err = 0, open(train_json).read(), ""
      else:
         code, stdout, err = run([segue, "train", manifest, "-o", model, "--json", "--quiet"])
         if not code:
            with open(train_json, "w") as fh:
               fh.write(stdout)
      if code:
         res[wt] = {"error": f"train exit {code}: {err}"}
         continue
      train = json.loads(stdout)
      r = {"train_seconds": train["train_seconds"], "final_loss": train["final_loss"], "loss": train["loss"],
           "replay_pct": 0.0, "run_status": []}
      if "diagnostics" in train:  # what `segue train --json` says of the fit, once it says something
         r["diagnostics"] = train["diagnostics"]
      for k, setup in enumerate(setups):
         rdir = os.path.join(d, f"run_{wt}_{k}")
         if reuse and os.path.exists(os.path.join(rdir, "metrics.json")):
            code, err = json.load(open(os.path.join(d, f"{wt}.status.json")))[k], ""
         else:
            code, _, err = run([segue, "run", manifest, "--model", model, "-o", rdir, "--variables",
                                setup, "--quiet"])
         r["run_status"].append(code)
         if not os.path.exists(os.path.join(rdir, "trajectory.csv")):
            r["error"] = f"run exit {code}: {err}"
            break
         cols = read_csv(os.path.join(rdir, "trajectory.csv"))
         r["replay_pct"] = max(r["replay_pct"], path_error_pct(cols, demos[k], reach))
         for key, v in other_errors(cols, demos[k], truth["fingers"]).items():
            r["replay_" + key] = max(r.get("replay_" + key, 0.0), v)
         if k == 0:
            r["weight_rmse"], r["distractor_max"] = weight_stats(cols, truth, profile)
            if wt == "diagonal":
               r["failure_class"] = failure_class(cols, truth, profile)
            r["blend_pct"] = rms_distance_pct(realised_targets(cols, forward(robot, q0s[0]), False),
                                              demo_targets, reach)
      with open(os.path.join(d, f"{wt}.status.json"), "w") as fh:
         json.dump(r["run_status"], fh)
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


def diagonal_recovered(res):
   dg = res.get("diagonal", {})
   return "weight_rmse" in dg and dg["weight_rmse"] <= WEIGHT_RMSE_MAX and dg["replay_pct"] <= REPLAY_MAX_PCT


def diagnostics_verdict(res):
   """'' when the diagonal model's diagnostics are right (flagged exactly when it is not
   recovered), else what is wrong."""
   flagged = res.get("diagonal", {}).get("diagnostics", {}).get("flagged")
   if flagged is None:
      return "no diagnostics"
   if flagged == diagonal_recovered(res):
      return ("recovered but flagged: " + "; ".join(res["diagonal"]["diagnostics"]["warnings"])
              if flagged else "not recovered and not flagged")
   return ""


def fmt(v, spec):
   return "—" if v is None else format(v, spec)


def table(results):
   lines = ["| seed | arm | fingers | skills (channels) | demos | hand-overs | diag w RMSE | diag replay % | "
            "diag blend % | distractor max | diag ori ° | diag fingers rad | diag s | full blend % | "
            "full replay % | full s | verdict | failure class | diagnostics |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
   for res in results:
      dg, fu = res.get("diagonal", {}), res.get("full", {})
      fails = verdict(res)
      lines.append(
          f"| {res['seed']} | {res.get('arm_joints', '—')} | {res.get('fingers', '—')} | "
          f"{res.get('skills', '—')} ({res.get('channels', '')}) | {res.get('demonstrations', '—')} | "
          f"{', '.join(str(p) for p in res.get('handovers', []))} | "
          f"{fmt(dg.get('weight_rmse'), '.3f')} | {fmt(dg.get('replay_pct'), '.2f')} | "
          f"{fmt(dg.get('blend_pct'), '.2f')} | {fmt(dg.get('distractor_max'), '.3f')} | "
          f"{fmt(dg.get('replay_orientation_deg'), '.2f')} | {fmt(dg.get('replay_fingers_rad'), '.3f')} | "
          f"{fmt(dg.get('train_seconds'), '.1f')} | {fmt(fu.get('blend_pct'), '.2f')} | "
          f"{fmt(fu.get('replay_pct'), '.2f')} | {fmt(fu.get('train_seconds'), '.1f')} | "
          f"{'ok' if not fails else '; '.join(fails)} | "
          f"{dg['failure_class']['label'] if dg.get('weight_rmse', 0) > WEIGHT_RMSE_MAX else ''} | "
          f"{'flagged' if dg.get('diagnostics', {}).get('flagged') else 'clean'} |")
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
           "passing": sum(1 for r in results if not verdict(r)),
           "diagonal_failures_flagged": sum(1 for r in results if not diagonal_recovered(r) and
                                            r.get("diagonal", {}).get("diagnostics", {}).get("flagged")),
           "diagonal_recovered_flagged": sum(1 for r in results if diagonal_recovered(r) and
                                             r.get("diagonal", {}).get("diagnostics", {}).get("flagged"))}


def main():
   ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
   ap.add_argument("first", type=int)
   ap.add_argument("last", type=int)
   ap.add_argument("out")
   ap.add_argument("--segue", default=os.environ.get("SEGUE", "segue"))
   ap.add_argument("--check", action="store_true")
   ap.add_argument("--check-diagnostics", action="store_true")
   ap.add_argument("--reuse", action="store_true",
                   help="measure again from the tasks, models and runs already in OUT (no training)")
   a = ap.parse_args()
   os.makedirs(a.out, exist_ok=True)
   results = []
   for seed in range(a.first, a.last + 1):
      res = measure_seed(seed, a.out, a.segue, a.reuse)
      res["verdict"] = verdict(res)
      with open(os.path.join(a.out, f"seed_{seed}", "result.json") if "arm_joints" in res
                else os.path.join(a.out, f"seed_{seed}.error.json"), "w") as fh:
         json.dump(res, fh, indent=1)
      results.append(res)
      res["diagnostics_verdict"] = diagnostics_verdict(res)
      print(f"seed {seed}: {'ok' if not res['verdict'] else '; '.join(res['verdict'])}; diagnostics "
            f"{res['diagnostics_verdict'] or 'right'}", flush=True)
   s = summary(results)
   with open(os.path.join(a.out, "results.json"), "w") as fh:
      json.dump({"summary": s, "seeds": results}, fh, indent=1)
   with open(os.path.join(a.out, "results.md"), "w") as fh:
      fh.write(table(results))
      fh.write(f"\ndiagonal recovered {s['diagonal_recovered']}/{s['seeds']}, full recovered "
               f"{s['full_recovered']}/{s['seeds']}, distractors ≤ {DISTRACTOR_MAX} in "
               f"{s['distractors_ok']}/{s['tasks_with_distractors']} tasks with distractors; diagnostics "
               f"flag {s['diagonal_failures_flagged']}/{s['seeds'] - s['diagonal_recovered']} diagonal "
               f"failures and {s['diagonal_recovered_flagged']}/{s['diagonal_recovered']} recovered\n")
   print(json.dumps(s))
   if a.check and s["passing"] != s["seeds"]:
      sys.exit(1)
   if a.check_diagnostics and any(r["diagnostics_verdict"] for r in results):
      sys.exit(1)


if __name__ == "__main__":
   main()
