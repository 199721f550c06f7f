#!/usr/bin/env python3
"""`segue demo`: demonstrations from joint recordings, through the real binary, one case per ctest test.

usage: demo_test.py --segue BIN --source-dir DIR --work DIR CASE

The recordings are made here from committed samples (their joint columns, with a time column) or
from formulas (a sinusoid, a step, a sweep of the WAM's wrist roll), so every expected value is
known independently of the code under test: the pick-and-place demonstrations' task-space columns
come from the reference's own forward kinematics, the pouring ones from `segue generate`, and the
filter's gain from the Butterworth formula. Exit 0 pass, 1 fail (the reason on stderr).
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
import cli_case  # noqa: E402
from cli_case import Failure, expect, expect_bad_input, expect_code  # noqa: E402

ARGS = None
WORK = None


def segue(*argv):
    return cli_case.run(ARGS.segue, argv, timeout=120)


def pick(name="teacher_diagonal.json"):
    return os.path.join(ARGS.source_dir, "samples", "pick_and_place", name)


def pouring(name="pouring_diagonal.json"):
    return os.path.join(ARGS.source_dir, "samples", "pouring", name)


def read_table(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def write_table(name, columns, values):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for row in values:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return path


def column(table, name):
    columns, values = table
    expect(name in columns, f"no column {name!r} in {columns}")
    return values[:, columns.index(name)]


def fresh_dir(name):
    path = os.path.join(WORK, name)
    os.makedirs(path)
    return path


def recording_of(demo_csv, dt, name, prefix="q_", rename=lambda joint: "q_" + joint):
    """The joint columns of a committed demonstration with a time column t = step * dt."""
    columns, values = read_table(demo_csv)
    joints = [c for c in columns if c.startswith("q_")]
    t = values[:, columns.index("step")] * dt
    q = values[:, [columns.index(c) for c in joints]]
    return write_table(name, ["t"] + [rename(j[2:]) for j in joints], np.column_stack([t, q])), joints


def demo_json(*argv):
    result = segue("demo", *argv, "--json")
    expect_code(result, 0)
    return json.loads(result.stdout), result


def teacher_recording(t, q_arm=None, fingers=None):
    """A teacher recording at times t: the arm at demo_single's first row (or q_arm(t)), the fingers
    at their rest angles (or fingers(t))."""
    columns, values = read_table(os.path.join(ARGS.source_dir, "samples", "pick_and_place", "data",
                                              "demo_single.csv"))
    joints = [c for c in columns if c.startswith("q_")]
    first = values[0, [columns.index(c) for c in joints]]
    q = np.tile(first, (len(t), 1))
    if q_arm is not None:
        q[:, 0:4] = q_arm(t)
    if fingers is not None:
        q[:, 4] = fingers(t)
    return ["t"] + joints, np.column_stack([t, q])


# ---- cases: the round trips ----------------------------------------------------------------------

def case_roundtrip_pick_and_place():
    """demo_single.csv's joints give back its task-space columns (the reference's own forward
    kinematics) to 1e-9, under the manifest's column names; the output, as the manifest's
    demonstration, validates with the same 399 samples and trains."""
    demo_csv = os.path.join(ARGS.source_dir, "samples", "pick_and_place", "data", "demo_single.csv")
    recording, joints = recording_of(demo_csv, 0.01, "recording.csv")
    out = os.path.join(WORK, "demo.csv")
    report, _ = demo_json(pick(), recording, "-o", out)
    produced, committed = read_table(out), read_table(demo_csv)
    expect(produced[0] == ["t", "s", *joints, "ori_x", "ori_y", "x", "y"], f"columns {produced[0]}")
    for name in ["s", "x", "y", "ori_x", "ori_y", *joints]:
        error = np.max(np.abs(column(produced, name) - column(committed, name)))
        expect(error < 1e-9, f"column {name}: off by {error:g}")
    expect(report["rows"] == 400 and report["output_rows"] == 400, f"rows {report}")
    expect(abs(report["rate_hz"] - 100.0) < 1e-6 and report["gaps"]["count"] == 0, f"{report}")
    expect(report["warnings"] == [], f"warnings {report['warnings']}")
    # The demonstration in the manifest, unchanged: validate and a short training.
    with open(pick()) as f:
        m = json.load(f)
    m["training"]["demonstrations"] = [out]
    m["training"]["epochs"] = m["training"]["full_epochs"] = 20
    folder = os.path.dirname(pick())
    m["robot"] = os.path.join(folder, m["robot"])
    for skill in m["skills"]:
        for key, value in skill.get("config", {}).items():
            if key.endswith("_file"):
                skill["config"][key] = os.path.join(folder, value)
    manifest = os.path.join(WORK, "manifest.json")
    with open(manifest, "w") as f:
        json.dump(m, f)
    result = segue("validate", manifest, "--json")
    expect_code(result, 0)
    expect(json.loads(result.stdout)["samples"] == 399, f"{result}")
    expect_code(segue("train", manifest, "-o", os.path.join(WORK, "model.json"), "--quiet"), 0)


def case_roundtrip_pouring():
    """The WAM with its hand (a URDF chain): a pouring demonstration's joints, named as the URDF
    names them ('/j1', no q_ prefix), give back its position, quaternion and hand columns."""
    demo_csv = pouring().replace("pouring_diagonal.json", os.path.join("data", "demo_0.csv"))
    recording, joints = recording_of(demo_csv, 0.01, "recording.csv", rename=lambda j: j)
    out = os.path.join(WORK, "demo.csv")
    report, _ = demo_json(pouring(), recording, "-o", out)
    produced, committed = read_table(out), read_table(demo_csv)
    for name in ["s", "x", "y", "z", "qw", "qx", "qy", "qz", *joints]:
        error = np.max(np.abs(column(produced, name) - column(committed, name)))
        expect(error < 1e-9, f"column {name}: off by {error:g}")
    expect(report["joint_columns"][0] == "/j1" and report["quaternion_sign_flips"] == 0, f"{report}")


def case_run_trajectory_as_recording():
    """A `segue run` trajectory read as a recording (its `time` and `q_` columns, the others left out
    with --ignore): the demonstration's quantities are the run's `<quantity>[i]` columns, exactly."""
    run = os.path.join(WORK, "run")
    result = segue("run", pick(), "--manual", "-o", run, "--quiet")
    expect(result.code in (0, 1), f"{result}")  # 1: the manual sequence fails checks
    trajectory = os.path.join(run, "trajectory.csv")
    columns, _ = read_table(trajectory)
    ignored = [c for c in columns if c != "time" and not c.startswith("q_")]
    out = os.path.join(WORK, "demo.csv")
    report, _ = demo_json(pick(), trajectory, "-o", out, "--ignore", ",".join(ignored))
    expect(report["time_column"] == "time", f"{report}")
    produced, ran = read_table(out), read_table(trajectory)
    pairs = {"x": "wrist.position[0]", "y": "wrist.position[1]", "ori_x": "wrist.orientation[0]",
             "ori_y": "wrist.orientation[1]", "q_lf0": "gripper.joints[0]", "q_rf2": "gripper.joints[5]"}
    for ours, theirs in pairs.items():
        error = np.max(np.abs(column(produced, ours) - column(ran, theirs)))
        expect(error < 1e-12, f"{ours} vs {theirs}: off by {error:g}")


def case_quaternion_sign_continuity():
    """The WAM's wrist roll swept over 2.2 pi: the tool's rotation passes w = 0, where the forward
    kinematics' quaternion (w >= 0) jumps to its antipode; the demonstration's stays continuous."""
    demo_csv = pouring().replace("pouring_diagonal.json", os.path.join("data", "demo_0.csv"))
    columns, values = read_table(demo_csv)
    joints = [c for c in columns if c.startswith("q_")]
    q0 = values[0, [columns.index(c) for c in joints]]
    n = 500
    t = np.arange(n) * 0.01
    q = np.tile(q0, (n, 1))
    q[:, joints.index("q_/j7")] = q0[joints.index("q_/j7")] + np.linspace(0, 2.2 * math.pi, n)
    recording = write_table("sweep.csv", ["t", *joints], np.column_stack([t, q]))
    out = os.path.join(WORK, "demo.csv")
    report, _ = demo_json(pouring(), recording, "-o", out)
    quat = np.column_stack([column(read_table(out), c) for c in ("qw", "qx", "qy", "qz")])
    expect(np.max(np.abs(np.linalg.norm(quat, axis=1) - 1)) < 1e-12, "not unit quaternions")
    steps = np.linalg.norm(np.diff(quat, axis=0), axis=1)
    dots = np.sum(quat[1:] * quat[:-1], axis=1)
    expect(np.min(dots) > 0.99 and np.max(steps) < 0.05,
           f"the quaternion jumps: min dot {np.min(dots):g}, largest step {np.max(steps):g}")
    expect(np.min(quat[:, 0]) < -0.1, "the sweep never took w below 0: no sign flip was tested")
    expect(report["quaternion_sign_flips"] >= 1, f"flips {report['quaternion_sign_flips']}")
    # The rotation itself is the forward kinematics' (each row ± the w >= 0 quaternion): a full turn
    # of the roll brings the tool back, the quaternion to its antipode.
    turn = int(round((n - 1) * 2.0 / 2.2))
    expect(np.max(np.abs(quat[turn] + quat[0])) < 2e-2, f"{quat[0]} vs {quat[turn]} after one turn")


# ---- cases: rate, gaps, resampling, filtering ----------------------------------------------------

def case_gaps_and_jitter_reported():
    """Rate (median step), jitter, and the gaps (steps above twice the median) with their place."""
    rng = np.random.default_rng(1)
    t = np.cumsum(np.full(300, 0.01) + rng.uniform(-1e-3, 1e-3, 300))
    t[120:] += 0.05  # a 60 ms gap before row 120 (file line 122)
    t[200:] += 0.02  # a 30 ms one before row 200
    columns, values = teacher_recording(t)
    recording = write_table("gappy.csv", columns, values)
    report, result = demo_json(pick(), recording, "-o", os.path.join(WORK, "demo.csv"))
    dt = np.diff(t)
    expect(abs(report["median_dt_s"] - np.median(dt)) < 1e-12, f"median {report['median_dt_s']}")
    expect(abs(report["rate_hz"] - 1 / np.median(dt)) < 1e-9, f"rate {report['rate_hz']}")
    jitter = math.sqrt(np.mean((dt - np.median(dt)) ** 2))
    expect(abs(report["jitter_rms_s"] - jitter) < 1e-12, f"jitter {report['jitter_rms_s']} vs {jitter}")
    gaps = report["gaps"]
    expect(gaps["count"] == 2, f"gaps {gaps}")
    expect(gaps["at_line"] == 122 and abs(gaps["at_time_s"] - t[119]) < 1e-12, f"gaps {gaps}")
    expect(abs(gaps["largest_s"] - dt[119]) < 1e-12, f"gaps {gaps}")
    expect([g["line"] for g in gaps["list"]] == [122, 202], f"gaps {gaps}")
    expect(abs(report["duration_s"] - (t[-1] - t[0])) < 1e-12, f"duration {report['duration_s']}")
    # The text report says the same.
    text = segue("demo", pick(), recording, "-o", os.path.join(WORK, "demo2.csv"))
    expect_code(text, 0)
    expect("2 gaps" in text.stdout and "line 122" in text.stdout, f"{text}")


def case_resampling():
    """--rate: the joints linearly interpolated onto a uniform grid from the first time on; a
    piecewise-linear motion comes back exactly, the phase runs from 0 to 1."""
    rng = np.random.default_rng(2)
    t = 0.3 + np.cumsum(rng.uniform(0.002, 0.02, 200))
    ramp = lambda t: np.column_stack([0.5 + 0.1 * t, 0.8 - 0.2 * t, 0.3 + 0.05 * t, -0.1 * t])
    columns, values = teacher_recording(t, q_arm=ramp)
    recording = write_table("irregular.csv", columns, values)
    out = os.path.join(WORK, "demo.csv")
    report, _ = demo_json(pick(), recording, "-o", out, "--rate", "100")
    produced = read_table(out)
    tt = column(produced, "t")
    expected_rows = int(math.floor((t[-1] - t[0]) * 100 * (1 + 1e-12))) + 1
    expect(len(tt) == expected_rows and report["output_rows"] == expected_rows, f"{len(tt)} rows")
    expect(np.max(np.abs(tt - (t[0] + np.arange(len(tt)) / 100))) < 1e-12, "not a uniform grid")
    arm = np.column_stack([column(produced, f"q_arm{i}") for i in range(4)])
    expect(np.max(np.abs(arm - ramp(tt))) < 1e-12, f"off by {np.max(np.abs(arm - ramp(tt))):g}")
    s = column(produced, "s")
    expect(s[0] == 0 and abs(s[-1] - 1) < 1e-15 and np.all(np.diff(s) > 0), "phase")
    expect(report["resampled"] and report["output_rate_hz"] == 100, f"{report}")
    # The recording's own rate differs from the task's 1/dt = 100 Hz: a warning, not an error.
    plain, result = demo_json(pick(), recording, "-o", os.path.join(WORK, "demo2.csv"))
    expect(any("control rate" in w for w in plain["warnings"]), f"{plain['warnings']}")
    expect("segue demo: warning: " in result.stderr and "--rate 100" in result.stderr, f"{result}")


def case_lowpass_sinusoid():
    """--cutoff: a finger joint's sinusoids come out scaled by the forward-backward Butterworth's
    gain 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^4), with no phase shift."""
    fs, fc = 100.0, 5.0
    t = np.arange(2000) / fs
    for f in (1.0, 5.0, 12.0):
        wave = lambda t: 0.2 + 0.1 * np.sin(2 * math.pi * f * t + 0.3)
        columns, values = teacher_recording(t, fingers=wave)
        recording = write_table(f"sine_{f:g}.csv", columns, values)
        out = os.path.join(WORK, f"demo_{f:g}.csv")
        report, _ = demo_json(pick(), recording, "-o", out, "--cutoff", fc)
        y = column(read_table(out), "q_lf0")[500:1500] - 0.2
        tm = t[500:1500]
        # least squares amplitude and phase of the middle half
        basis = np.column_stack([np.sin(2 * math.pi * f * tm), np.cos(2 * math.pi * f * tm)])
        (a, b), *_ = np.linalg.lstsq(basis, y, rcond=None)
        gain = math.hypot(a, b) / 0.1
        phase = math.atan2(b, a)
        expected = 1 / (1 + (math.tan(math.pi * f / fs) / math.tan(math.pi * fc / fs)) ** 4)
        expect(abs(gain - expected) < 1e-3 * max(expected, 1e-2),
               f"{f} Hz: gain {gain:.6f}, expected {expected:.6f}")
        expect(abs(phase - 0.3) < 1e-3 or expected < 1e-2, f"{f} Hz: phase {phase:.5f}, expected 0.3")
        expect(report["cutoff_hz"] == fc, f"{report}")
    # a cutoff at or above the Nyquist frequency, and one on non-uniform samples: bad input
    out_dir = fresh_dir("out")
    expect_bad_input(segue("demo", pick(), recording, "-o", os.path.join(out_dir, "d.csv"), "--cutoff", 50),
                     recording, "below half the sample rate (50 Hz)", out_dir=out_dir)
    columns, values = teacher_recording(np.cumsum(np.r_[0.01, np.full(99, 0.01), 0.05, np.full(99, 0.01)]))
    gappy = write_table("gappy.csv", columns, values)
    expect_bad_input(segue("demo", pick(), gappy, "-o", os.path.join(out_dir, "d.csv"), "--cutoff", 5),
                     gappy, "uniform samples", "--rate", out_dir=out_dir)
    expect_code(segue("demo", pick(), gappy, "-o", os.path.join(out_dir, "d.csv"), "--cutoff", 5,
                      "--rate", 100, "--quiet"), 0)


def case_lowpass_step():
    """A step of a finger joint through the zero-phase filter: symmetric about the step (no delay),
    the levels kept away from it, the overshoot of the squared Butterworth (a few per cent), and a
    constant passes unchanged."""
    fs = 100.0
    t = np.arange(400) / fs
    step = lambda t: np.where(t < 2.0, 0.1, 0.5)
    columns, values = teacher_recording(t, fingers=step)
    recording = write_table("step.csv", columns, values)
    out = os.path.join(WORK, "demo.csv")
    demo_json(pick(), recording, "-o", out, "--cutoff", 4)
    produced = read_table(out)
    y = column(produced, "q_lf0")
    # The step is between rows 199 and 200: y(199 - k) - 0.3 = -(y(200 + k) - 0.3).
    k = np.arange(150)
    expect(np.max(np.abs((y[199 - k] - 0.3) + (y[200 + k] - 0.3))) < 1e-9, "not symmetric: delayed")
    expect(abs(y[0] - 0.1) < 1e-6 and abs(y[-1] - 0.5) < 1e-6, f"levels {y[0]}, {y[-1]}")
    overshoot = (np.max(y) - 0.5) / 0.4
    expect(0 < overshoot < 0.1, f"overshoot {overshoot:.4f}")
    rest = column(produced, "q_lf1")  # constant
    expect(np.max(np.abs(rest - rest[0])) < 1e-12, "a constant joint changed")


# ---- cases: the command line ---------------------------------------------------------------------

def case_bad_arguments():
    """Command-line and mapping errors: exit 2, one line naming what is wrong, nothing written."""
    demo_csv = os.path.join(ARGS.source_dir, "samples", "pick_and_place", "data", "demo_single.csv")
    recording, _ = recording_of(demo_csv, 0.01, "recording.csv")
    out_dir = fresh_dir("out")
    out = os.path.join(out_dir, "d.csv")
    expect_bad_input(segue("demo", pick(), "-o", out), "missing RECORDING", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording), "missing -o", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--rate", "fast"), "--rate", "'fast'",
                     out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--rate", "-5"), "--rate", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--joint", "arm9=q_arm0"),
                     recording, "no joint 'arm9'", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--ignore", "dq_arm0"),
                     recording, "column 'dq_arm0'", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--demonstration", "3"),
                     "no demonstration 3", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), recording, "-o", out, "--rate", "1e9"),
                     "more than 2000000", out_dir=out_dir)
    # -o the recording itself: refused, the recording left as it was
    before = open(recording).read()
    result = segue("demo", pick(), recording, "-o", recording)
    expect(result.code == 2 and "the recording itself" in result.stderr, f"{result}")
    expect(open(recording).read() == before, "the recording was overwritten")
    # a column mapped explicitly, the others ignored: a `segue run` trajectory read as a recording
    columns, values = read_table(recording)
    renamed = write_table("renamed.csv", ["t", "shoulder"] + columns[2:] + ["effort_0"],
                          np.column_stack([values, np.zeros(len(values))]))
    expect_bad_input(segue("demo", pick(), renamed, "-o", out), renamed, "no column for joint 'arm0'",
                     "no joint: 'shoulder', 'effort_0'", out_dir=out_dir)
    expect_bad_input(segue("demo", pick(), renamed, "-o", out, "--joint", "arm0=shoulder"), renamed,
                     "column 'effort_0': not the time", "--ignore effort_0", out_dir=out_dir)
    expect_code(segue("demo", pick(), renamed, "-o", out, "--joint", "arm0=shoulder", "--ignore",
                      "effort_0", "--quiet"), 0)
    expect(read_table(out)[1].shape == (400, 16), "mapped recording")
    # `segue help demo` and the command list
    listing = segue("--help")
    expect("  demo " in listing.stdout, "segue --help does not list demo")
    expect_code(segue("help", "demo"), 0)


def case_joint_limit_warning():
    """A joint beyond its limits (by more than 0.05 rad): a warning naming the joint and the worst
    line, the demonstration still written (exit 0)."""
    t = np.arange(100) / 100.0
    columns, values = teacher_recording(t)
    values[40, columns.index("q_arm2")] = 7.0  # limits +-6.083
    recording = write_table("limits.csv", columns, values)
    report, result = demo_json(pick(), recording, "-o", os.path.join(WORK, "demo.csv"))
    expect(len(report["warnings"]) == 1 and "joint 'arm2'" in report["warnings"][0]
           and "line 42" in report["warnings"][0], f"{report['warnings']}")
    expect("segue demo: warning: " + recording in result.stderr, f"{result}")


CASES = {name[5:]: f for name, f in globals().items() if name.startswith("case_")}


def main():
    global ARGS, WORK
    ap = argparse.ArgumentParser()
    ap.add_argument("--segue", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=sorted(CASES))
    ARGS = ap.parse_args()
    ARGS.source_dir = os.path.abspath(ARGS.source_dir)
    WORK = os.path.join(os.path.abspath(ARGS.work), ARGS.case)
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    try:
        CASES[ARGS.case]()
    except Failure as e:
        print(f"FAIL {ARGS.case}: {e}", file=sys.stderr)
        return 1
    print(f"ok {ARGS.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
