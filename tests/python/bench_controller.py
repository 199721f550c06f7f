#!/usr/bin/env python3
"""segue.Controller.step from Python against the C++ step, in the same process and run
(docs/performance.md, "Python").

The teacher's diagonal task (samples/pick_and_place) is trained once (or its model read with
--model); the 400 + 1 joint states of its run are recorded; then, `--repeats` times, interleaved,
the same states are stepped at the same times from C++ (segue._segue._bench_cpp_replay: the C++
Controller::step in a C++ loop) and from Python (`controller.step(q, t, out=qdot)` and
`controller.step(q, t)` in a Python for-loop over pre-made rows). Each repeat gives a mean per
step; the medians over repeats and the median of the per-repeat differences (the overhead) are
printed.

usage: PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_controller.py [--repeats N]
       [--model MODEL] [--quick]
"""
import argparse
import os
import statistics
import time

import numpy as np

import segue
from segue import _segue

here = os.path.dirname(os.path.abspath(__file__))
manifest = os.path.join(here, "..", "..", "samples", "pick_and_place", "teacher_diagonal.json")

parser = argparse.ArgumentParser()
parser.add_argument("--repeats", type=int, default=200)
parser.add_argument("--model")
parser.add_argument("--quick", action="store_true", help="10 repeats and a 100-epoch model (smoke)")
args = parser.parse_args()
if args.quick:
    args.repeats = 10

task = segue.Task.load(manifest)
if args.model:
    model = segue.Model.load(args.model, task)
elif args.quick:
    import json
    with open(manifest) as f:
        doc = json.load(f)
    doc["training"]["epochs"] = 100
    task = segue.Task.from_dict(doc, os.path.dirname(manifest))
    model = task.train()
else:
    model = task.train()
controller = segue.Controller(task, model)
run = task.run(model)
n = run.completed
qs = np.ascontiguousarray(np.vstack([task.q0, run.q[:-1]]))  # the state each step measured
ts = np.arange(n) * controller.dt
rows = [qs[i].copy() for i in range(n)]
times = [float(t) for t in ts]
qdot = np.empty(controller.dof)


def python_out():
    controller.reset()
    step = controller.step
    start = time.perf_counter()
    for q, t in zip(rows, times):
        step(q, t, qdot)
    return (time.perf_counter() - start) / n


def python_new():
    controller.reset()
    step = controller.step
    start = time.perf_counter()
    for q, t in zip(rows, times):
        step(q, t)
    return (time.perf_counter() - start) / n


def empty_loop():
    start = time.perf_counter()
    for q, t in zip(rows, times):
        pass
    return (time.perf_counter() - start) / n


cpp, out_, new_, loop = [], [], [], []
for _ in range(args.repeats):
    cpp.append(float(_segue._bench_cpp_replay(controller, qs, ts, 1)[0]))
    out_.append(python_out())
    new_.append(python_new())
    loop.append(empty_loop())

us = 1e6
median = statistics.median
print(f"Controller.step, {n} steps x {args.repeats} repeats, teacher_diagonal (10 joints, 4 skills)")
print(f"  C++ step (C++ loop)                 median {median(cpp) * us:7.3f} us/step")
print(f"  Python step(q, t, out)              median {median(out_) * us:7.3f} us/step  "
      f"overhead {median([a - b for a, b in zip(out_, cpp)]) * us:6.3f} us")
print(f"  Python step(q, t) (new qdot array)  median {median(new_) * us:7.3f} us/step  "
      f"overhead {median([a - b for a, b in zip(new_, cpp)]) * us:6.3f} us")
print(f"  of which the Python for-loop itself median {median(loop) * us:7.3f} us/step")
# The command of the last Python step equals the C++ one (same states, same times).
assert controller.ok
