#!/usr/bin/env python3
"""Training from Python against `segue train`, CPU time (docs/performance.md, "Python").

Each of `--runs` rounds (interleaved) trains MANIFEST both ways with the same seed: the CLI as
`segue train MANIFEST -o MODEL --quiet` (its CPU time and its children's, from getrusage), and
Python as Task.load + Task.train + Model.save in this process (process_time plus its children:
the plugin scanner). The medians and their ratio are printed; both model files must be equal.

usage: PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_training.py --segue build/hosts/segue/segue
       [--runs 5] [MANIFEST]
"""
import argparse
import os
import resource
import statistics
import subprocess
import tempfile
import time

import segue

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--segue", required=True)
parser.add_argument("--runs", type=int, default=5)
parser.add_argument("manifest", nargs="?",
                    default=os.path.join(here, "..", "..", "samples", "pick_and_place", "teacher_diagonal.json"))
args = parser.parse_args()


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


cli, py = [], []
with tempfile.TemporaryDirectory() as tmp:
    for i in range(args.runs):
        before = children_cpu()
        subprocess.run([args.segue, "train", args.manifest, "-o", os.path.join(tmp, "cli.json"), "--quiet"],
                       check=True, stderr=subprocess.DEVNULL)  # its warnings: Python has them as model.warnings
        cli.append(children_cpu() - before)

        before, own = children_cpu(), time.process_time()
        task = segue.Task.load(args.manifest)
        task.train().save(os.path.join(tmp, "py.json"))
        py.append(time.process_time() - own + children_cpu() - before)
        del task
        with open(os.path.join(tmp, "cli.json"), "rb") as a, open(os.path.join(tmp, "py.json"), "rb") as b:
            assert a.read() == b.read(), "the model files differ"

m_cli, m_py = statistics.median(cli), statistics.median(py)
print(f"training {os.path.basename(args.manifest)}, CPU time, medians of {args.runs}:")
print(f"  segue train   {m_cli:.3f} s   (runs: {', '.join(f'{x:.3f}' for x in cli)})")
print(f"  Python        {m_py:.3f} s   (runs: {', '.join(f'{x:.3f}' for x in py)})")
print(f"  Python / CLI  {m_py / m_cli:.3f}")
