#!/usr/bin/env python3
"""CLI tests of `segue train --checkpoint/--resume`, one case per ctest test.

usage: checkpoint_test.py --segue BIN --shim LIB --samples DIR --work DIR CASE

Reuses tests/task/cli_test.py's helpers (sample manifests made portable, running segue, one-line
error checks). An interruption is real: segue runs with LIB (kill_after_rename.c) preloaded, which
kills it with SIGKILL right after the Nth checkpoint it writes; N is chosen so that the training
dies at the first checkpoint at or after a given epoch (counted over both stages).
Exit 0 pass, 1 fail (with the reason on stderr).
"""
import argparse
import json
import os
import shutil
import signal
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "task"))
import cli_test  # noqa: E402
from cli_test import Failure, expect, expect_bad_input, expect_code, quick, sample, segue, write_json  # noqa: E402

EPOCHS = 60  # per stage
EVERY = 25   # checkpoints at 25, 50 and 60 of each stage
STAGE_CHECKPOINTS = (25, 50, 60)


def checkpoint_epochs(stages):
    """The epochs (counted over the stages) after which a training of `stages` stages checkpoints."""
    return [stage * EPOCHS + e for stage in range(stages) for e in STAGE_CHECKPOINTS]


def killed_at(stop, done, stages, ckpt, argv):
    """Runs segue `argv`, resumed after `done` epochs, killed right after its first checkpoint at or
    after epoch `stop`. Returns (that checkpoint's epoch, the result)."""
    epochs = checkpoint_epochs(stages)
    target = min(e for e in epochs if e >= stop)
    renames = sum(1 for e in epochs if done < e <= target)
    env = {"LD_PRELOAD": cli_test.ARGS.shim,
           "SEGUE_TEST_KILL_RENAME_TO": os.path.basename(ckpt),
           "SEGUE_TEST_KILL_AT_RENAME": str(renames),
           # ASan (.ci/sanitize) wants its runtime first in the library list; the shim is fine.
           "ASAN_OPTIONS": ":".join(filter(None, [os.environ.get("ASAN_OPTIONS"), "verify_asan_link_order=0"]))}
    r = segue(*argv, env=env)
    expect_code(r, -signal.SIGKILL)
    return target, r


def work(name):
    return os.path.join(cli_test.WORK, name)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def uninterrupted(manifest):
    model = work("uninterrupted.model.json")
    expect_code(segue("train", manifest, "-o", model, "--quiet"), 0)
    return read(model)


def interrupted(manifest, stops, name, stages):
    """Trains killed after each epoch in `stops` (resuming in between), then to the end."""
    ckpt, model = work(name + ".ckpt.json"), work(name + ".model.json")
    done = 0
    for i, stop in enumerate(stops):
        argv = ["train", manifest, "-o", model, "--quiet"]
        argv += ["--checkpoint", ckpt, "--checkpoint-every", EVERY] if i == 0 else ["--resume", ckpt]
        target, r = killed_at(stop, done, stages, ckpt, argv)
        expect(not os.path.exists(model), f"a model was written by an interrupted run\n{r}")
        c = json.loads(read(ckpt))
        expect(c["format"] == "segue.checkpoint" and c["version"] == 1, f"not a checkpoint: {c.get('format')}")
        done = c["epochs_done"] + (EPOCHS if c["stage"] == "full" else 0)
        expect(done == target and done >= stop and len(c["loss_history"]) == done,
               f"stop {stop}: checkpoint at {c['stage']} epoch {c['epochs_done']}, {len(c['loss_history'])} losses")
    expect_code(segue("train", manifest, "-o", model, "--quiet", "--resume", ckpt), 0)
    return read(model)


def full_manifest():
    return write_json("full.json", quick(sample("teacher_full"), EPOCHS))


def diagonal_manifest():
    return write_json("diagonal.json", quick(sample("teacher_diagonal"), EPOCHS))


def case_resume_diagonal_is_byte_identical():
    m = diagonal_manifest()
    reference = uninterrupted(m)
    expect(interrupted(m, [25], "mid", 1) == reference, "resumed at epoch 25: the model differs")
    expect(interrupted(m, [20, 50], "twice", 1) == reference, "resumed at 25 then 50: the model differs")


def case_resume_full_is_byte_identical():
    m = full_manifest()
    reference = uninterrupted(m)
    # Mid-diagonal, the end of the diagonal stage, mid-full, and all of them in one chain.
    for stops, name in (([25], "diag"), ([60], "stage_end"), ([85], "full"), ([25, 60, 85, 110], "chain")):
        expect(interrupted(m, stops, name, 2) == reference, f"resumed after {stops}: the model differs")


def stopped_checkpoint(manifest, stop=25):
    ckpt = work("stopped.ckpt.json")
    killed_at(stop, 0, 2, ckpt, ["train", manifest, "-o", work("x.model.json"), "--quiet",
                                 "--checkpoint", ckpt, "--checkpoint-every", EVERY])
    return ckpt


def refused(manifest, ckpt, *needles):
    out = work("refused")
    os.makedirs(out, exist_ok=True)
    r = segue("train", manifest, "-o", os.path.join(out, "model.json"), "--quiet", "--resume", ckpt)
    expect_bad_input(r, ckpt, *needles, out_dir=out)


def case_resume_refuses_other_manifest():
    ckpt = stopped_checkpoint(full_manifest(), 85)
    refused(diagonal_manifest(), ckpt, "/fingerprint/weights/type")  # another weight model
    other = quick(sample("teacher_full"), EPOCHS)
    other["training"]["batch"] = 50
    refused(write_json("other_batch.json", other), ckpt, "/training/batch")
    out = work("seeded")
    os.makedirs(out)
    r = segue("train", full_manifest(), "-o", os.path.join(out, "m.json"), "--quiet", "--resume", ckpt,
              "--seed", "7")
    expect_bad_input(r, ckpt, "/training/seed", out_dir=out)


def case_resume_refuses_corrupt_checkpoint():
    m = full_manifest()
    ckpt = stopped_checkpoint(m, 85)
    text = read(ckpt).decode()
    c = json.loads(text)

    def variant(name, content):
        path = work(name)
        with open(path, "w") as f:
            f.write(content if isinstance(content, str) else json.dumps(content))
        return path

    refused(m, variant("truncated.json", text[: len(text) // 2]), "truncated.json")
    refused(m, variant("garbled.json", text.replace('"adam"', '"adam" 17', 1)), "garbled.json")
    refused(m, variant("empty.json", ""), "empty.json")
    cases = [
        ("format", lambda d: d.update(format="segue.model"), "checkpoint"),
        ("version", lambda d: d.update(version=2), "/version"),
        ("stage", lambda d: d.update(stage="middle"), "/stage"),
        ("epochs", lambda d: d.update(epochs_done=61), "/epochs_done"),
        ("params", lambda d: d["parameters"].pop(), "/parameters"),
        ("param_type", lambda d: d["parameters"].__setitem__(3, "x"), "/parameters/3"),
        ("adam_m", lambda d: d["adam"]["m"].pop(), "/adam/m"),
        ("adam_steps", lambda d: d["adam"].update(steps=3), "/adam/steps"),
        ("adam_missing", lambda d: d["adam"].pop("v"), "/adam"),
        ("adam_v_type", lambda d: d["adam"].update(v=1.5), "/adam/v"),
        ("history", lambda d: d["loss_history"].pop(), "/loss_history"),
        ("diagonal", lambda d: d.pop("diagonal"), "diagonal"),
    ]
    for name, mutate, needle in cases:
        d = json.loads(text)
        mutate(d)
        refused(m, variant(name + ".json", d), name + ".json", needle)
    expect(c["stage"] == "full", "the stop at epoch 85 should be in the full stage")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--segue", required=True)
    parser.add_argument("--shim", required=True)
    parser.add_argument("--samples", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("case")
    args = parser.parse_args()
    args.samples = os.path.abspath(args.samples)
    args.segue = os.path.abspath(args.segue)
    args.shim = os.path.abspath(args.shim)
    cli_test.ARGS = args
    case = globals().get("case_" + args.case)
    if case is None:
        print(f"checkpoint_test.py: no case '{args.case}'", file=sys.stderr)
        return 2
    os.makedirs(args.work, exist_ok=True)
    cli_test.WORK = tempfile.mkdtemp(prefix=args.case + ".", dir=args.work)
    try:
        case()
    except Failure as failure:
        print(f"FAILED {args.case}: {failure}\n(work folder kept: {cli_test.WORK})", file=sys.stderr)
        return 1
    shutil.rmtree(cli_test.WORK)
    print(f"passed {args.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
