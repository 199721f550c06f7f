#!/usr/bin/env python3
"""The pick-and-place sample from Python (docs/python.md): train the teacher's diagonal W, run it,
plot the learned skill weights with matplotlib, and step a segue.Controller in a loop.

usage: PYTHONPATH=build/python /usr/bin/python3 samples/python/pick_and_place.py [OUT_DIR]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np

import segue

here = os.path.dirname(os.path.abspath(__file__))
manifest = os.path.join(here, "..", "pick_and_place", "teacher_diagonal.json")
out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "pick_and_place_python")
os.makedirs(out, exist_ok=True)

# 1. Train (the GIL is released meanwhile; progress comes back every epoch).
task = segue.Task.load(manifest)
last = {}


def progress(stage, epoch, epochs, loss):
    if epoch == epochs or epoch % 500 == 0:
        print(f"  {stage} epoch {epoch}/{epochs}: loss {loss:.6g}")
    last["loss"] = loss


model = task.train(seed=0, progress=progress)
model.save(os.path.join(out, "teacher.model.json"))  # what `segue train` writes
for warning in model.warnings:
    print("warning:", warning)

# 2. Run: arrays by quantity and skill name, checks as a dict.
result = task.run(model)
result.write(os.path.join(out, "run"))  # trajectory.csv and metrics.json, as `segue run`
for name, check in result.checks.items():
    verdict = "" if check["bound"] is None and "min" not in check else ("pass" if check["pass"] else "FAIL")
    print(f"  {name:<28} {check['value']:>10.4g}  {verdict}")
print("report:", task.report(os.path.join(out, "run"), os.path.join(out, "teacher.model.json")))

# 3. Plot the learned weights w_k(s) and the wrist's path.
fig, (weights_axis, path_axis) = plt.subplots(1, 2, figsize=(10, 4))
for skill, w in result.weights.items():
    weights_axis.plot(result.phase, w, label=skill)
weights_axis.set(xlabel="phase s", ylabel="weight w_k(s)", title="learned skill weights")
weights_axis.legend()
wrist = result.trajectory["wrist.position"]
path_axis.plot(wrist[:, 0], wrist[:, 1])
path_axis.set(xlabel="x", ylabel="y", title="wrist path", aspect="equal")
fig.tight_layout()
fig.savefig(os.path.join(out, "weights.png"), dpi=100)
print("plot:", os.path.join(out, "weights.png"))

# 4. Step a controller in your own loop (a simulated robot here: q <- q + qdot dt).
controller = segue.Controller(task, model)
controller.reset()
q = controller.q0.copy()
qdot = np.empty(controller.dof)  # the command lands here: no allocation per step
for t in range(controller.planned_steps):
    controller.step(q, t * controller.dt, out=qdot)
    if not controller.ok:
        raise SystemExit(f"controller stopped: {controller.status['message']}")
    q += qdot * controller.dt
print("controller:", controller.planned_steps, "steps; same end as the run:",
      bool(np.array_equal(q, result.q[-1])))
# (Failed checks are the task's outcome, as `segue run` prints them: result.check() would raise
# segue.TaskFailed. This script fails only if the controller loop leaves the run's trajectory.)
sys.exit(0 if np.array_equal(q, result.q[-1]) else 1)
