"""What the CLI test scripts share (tests/task/cli_test.py, tests/demo/demo_test.py): run the real
`segue` binary and judge its exit code, its one-line error and what it left behind."""
import os
import subprocess


class Failure(Exception):
    pass


def expect(condition, what):
    if not condition:
        raise Failure(what)


class Result:
    def __init__(self, argv, proc):
        self.argv, self.code, self.stdout, self.stderr = argv, proc.returncode, proc.stdout, proc.stderr

    def __str__(self):
        return (f"$ {' '.join(self.argv)}\nexit {self.code}\n--- stdout\n{self.stdout[-2000:]}"
                f"\n--- stderr\n{self.stderr[-2000:]}")


def run(binary, argv, env=None, timeout=300):
    """`binary argv...` with only the bundled plugins (SEGUE_PLUGIN_PATH unset) unless `env` sets it."""
    full = [binary, *map(str, argv)]
    run_env = dict(os.environ)
    run_env.pop("SEGUE_PLUGIN_PATH", None)
    run_env.update(env or {})
    return Result(full, subprocess.run(full, capture_output=True, text=True, env=run_env,
                                       timeout=timeout))


def expect_code(result, code):
    expect(result.code == code, f"expected exit {code}\n{result}")


def expect_bad_input(result, *needles, out_dir=None):
    """Exit 2, exactly one line on stderr containing every needle, and nothing written in out_dir."""
    expect_code(result, 2)
    lines = result.stderr.splitlines()
    expect(len(lines) == 1 and result.stderr.endswith("\n"),
           f"expected exactly one line on stderr\n{result}")
    for needle in needles:
        expect(needle in lines[0], f"stderr does not name {needle!r}\n{result}")
    if out_dir is not None:
        left = sorted(os.listdir(out_dir))
        expect(not left, f"output written despite the error: {left}\n{result}")
