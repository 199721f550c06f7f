// The `segue` sub-commands. To add one: write `int cmd_NAME(int argc, char **argv)` in
// cmd_NAME.cpp (picked up by CMake's glob) and add one SEGUE_COMMAND line below.
// argv[0] is the command name; main() handles `segue help NAME` and `segue NAME --help` by
// printing `help`, whose first line is the summary shown by `segue --help`.
// Exit codes: 0 success, 1 task failed, 2 bad input, 3 a plugin misbehaved.
#pragma once

#define SEGUE_COMMANDS(SEGUE_COMMAND)                                                              \
   SEGUE_COMMAND(                                                                                  \
       plugins, "List the skills found on the plugin search path, and the rejected libraries.\n"   \
                "\n"                                                                               \
                "usage: segue plugins [--json] [--path FILE_OR_DIR]...\n"                          \
                "\n"                                                                               \
                "example: segue plugins --path build/plugins\n"                                    \
                "\n"                                                                               \
                "  --json         machine-readable output: each skill with its channels and\n"     \
                "                 its config_schema (the plugin's JSON Schema, or null)\n"         \
                "  --path P       also search P (a library or a directory), before\n"              \
                "                 SEGUE_PLUGIN_PATH, the install and the build directories\n"      \
                "\n"                                                                               \
                "Exits 0 even when some libraries are rejected; each rejection gives its reason.") \
   SEGUE_COMMAND(                                                                                  \
       validate,                                                                                   \
       "Check a task manifest: schema, plugins, bindings, demonstration files.\n"                  \
       "\n"                                                                                        \
       "usage: segue validate MANIFEST [--variables FILE] [--json] [--quiet]\n"                    \
       "                      [--plugin-path P]...\n"                                              \
       "\n"                                                                                        \
       "example: segue validate samples/pick_and_place/teacher_diagonal.json\n"                    \
       "\n"                                                                                        \
       "  --variables FILE  values of the manifest's /variables (a JSON object name ->\n"          \
       "                value); an undeclared name is an error (exit 2)\n"                         \
       "\n"                                                                                        \
       "Loads the plugins, creates every skill with its config, composes the blend\n"              \
       "problem and reads the demonstrations, without training. Exit 0 valid, 2 bad\n"             \
       "input, 3 a plugin misbehaved.")                                                            \
   SEGUE_COMMAND(                                                                                  \
       train,                                                                                      \
       "Learn the skill weights W(s) of a task from its demonstrations.\n"                         \
       "\n"                                                                                        \
       "usage: segue train MANIFEST -o MODEL [--seed N] [--checkpoint CKPT\n"                      \
       "         [--checkpoint-every N]] [--resume CKPT] [--variables FILE]\n"                     \
       "         [--json] [--quiet]\n"                                                             \
       "\n"                                                                                        \
       "example: segue train samples/pick_and_place/teacher_diagonal.json -o teacher.model.json\n" \
       "\n"                                                                                        \
       "  -o MODEL      the model file to write (atomically)\n"                                    \
       "  --seed N      overrides /training/seed of the manifest\n"                                \
       "  --variables FILE  values of the manifest's /variables (a JSON object name ->\n"          \
       "                value); an undeclared name is an error (exit 2)\n"                         \
       "  --checkpoint CKPT   write a checkpoint (atomically) every N epochs and at\n"             \
       "                the end of each stage\n"                                                   \
       "  --checkpoint-every N  epochs between checkpoints (default 100)\n"                        \
       "  --resume CKPT continue from a checkpoint (and keep checkpointing to it unless\n"         \
       "                --checkpoint says otherwise); gives the same model file, byte\n"           \
       "                for byte, as an uninterrupted run. A checkpoint of another\n"              \
       "                task or training setting is refused (exit 2)\n"                            \
       "  --json        one JSON object on stdout: train_seconds, epochs, final_loss\n"            \
       "  --quiet       no progress bar, no summary\n"                                             \
       "\n"                                                                                        \
       "A full-W manifest trains the diagonal model first, then the full model.")                  \
   SEGUE_COMMAND(                                                                                  \
       run, "Execute a task with a trained model (or --manual) and evaluate its checks.\n"         \
            "\n"                                                                                   \
            "usage: segue run MANIFEST (--model MODEL | --manual) -o DIR\n"                        \
            "                 [--variables FILE] [--report] [--json] [--quiet]\n"                  \
            "\n"                                                                                   \
            "example: segue run samples/pick_and_place/teacher_diagonal.json \\\n"                 \
            "           --model teacher.model.json -o out/teacher --report\n"                      \
            "example: segue run samples/pouring/pouring_full.json --manual \\\n"                   \
            "           --variables samples/pouring/setups/new_0.json -o out/manual\n"             \
            "\n"                                                                                   \
            "  --model MODEL  the trained weights W(s) (segue train)\n"                            \
            "  --manual       no model: the manual sequence, without blending\n"                   \
            "                 (/execution/manual: each skill alone at full weight until\n"         \
            "                 it slows to speed_fraction of its peak, then the next)\n"            \
            "  --variables FILE  values of the manifest's /variables (a JSON object name ->\n"     \
            "                value); an undeclared name is an error (exit 2)\n"                    \
            "\n"                                                                                   \
            "Writes DIR/trajectory.csv (one row per step: phase, joints, quantities,\n"            \
            "skill weights) and DIR/metrics.json (every check: value, bound, pass).\n"             \
            "--report also writes DIR/report.html (see 'segue help report').\n"                    \
            "--json prints metrics.json's content on stdout. Exit 0 all checks pass,\n"            \
            "1 a check failed or the run stopped safely, 2 bad input, 3 a skill failed.")          \
   SEGUE_COMMAND(                                                                                  \
       report,                                                                                     \
       "Write DIR/report.html: the plots of a run, one self-contained HTML file.\n"                \
       "\n"                                                                                        \
       "usage: segue report DIR [--manifest MANIFEST] [--model MODEL] [--quiet]\n"                 \
       "\n"                                                                                        \
       "  DIR            the output folder of 'segue run' (trajectory.csv, metrics.json)\n"        \
       "  --manifest M   the task manifest (default: the one metrics.json records)\n"              \
       "  --model MODEL  the model file, named in the report's header\n"                           \
       "\n"                                                                                        \
       "Plots (inline SVG): the skill weights over the phase stacked per softmax\n"                \
       "group, each quantity demonstrated vs reproduced, over the phase and per\n"                 \
       "component over time, joint values against their limits, snapshots of a planar\n"           \
       "arm, a 3-D view of a URDF robot with a step slider (Debian's three.js inline,\n"           \
       "omitted with a note without it), and the checks with pass/fail\n"                          \
       "(docs/reports.md).\n"                                                                      \
       "\n"                                                                                        \
       "example: segue report out/teacher_diagonal\n"                                              \
       "\n"                                                                                        \
       "Exit 0 written, 2 bad input (missing or unreadable run files, bad manifest).")             \
   SEGUE_COMMAND(                                                                                  \
       generate,                                                                                   \
       "Make a demonstration with a known answer: the task's skills run with given weights.\n"     \
       "\n"                                                                                        \
       "usage: segue generate MANIFEST --profile PROFILE.csv -o DEMO.csv\n"                        \
       "         [--variables FILE]\n"                                                             \
       "\n"                                                                                        \
       "example: segue generate samples/pick_and_place/generated_diagonal.json \\\n"               \
       "           --profile samples/pick_and_place/data/demo_single.csv -o demo.csv\n"            \
       "\n"                                                                                        \
       "PROFILE.csv has a phase column 's' and a column 'w_<skill>' per skill; the\n"              \
       "weights are interpolated in s, W = diag(w_k I). Runs /execution from its q0 and\n"         \
       "writes step, s, q_<joint>..., the quantities under the manifest's demonstration\n"         \
       "column names, and w_<skill>... (the ground truth for weight_rmse checks).\n"               \
       "--variables FILE sets the manifest's /variables (the set-up to record in).")               \
   SEGUE_COMMAND(                                                                                  \
       demo,                                                                                       \
       "Make a demonstration from a joint recording: forward kinematics of the quantities.\n"      \
       "\n"                                                                                        \
       "usage: segue demo MANIFEST RECORDING.csv -o DEMO.csv [--rate HZ] [--cutoff HZ]\n"          \
       "         [--demonstration N] [--time-column T] [--joint JOINT=COLUMN]...\n"                \
       "         [--ignore A,B,...]... [--variables FILE] [--plugin-path P]...\n"                  \
       "         [--json] [--quiet]\n"                                                             \
       "\n"                                                                                        \
       "example: segue demo samples/pick_and_place/teacher_diagonal.json robot_log.csv \\\n"       \
       "           -o data/demo_new.csv --rate 100 --cutoff 5\n"                                   \
       "\n"                                                                                        \
       "RECORDING.csv: a time column (t or time, seconds, strictly increasing) and one\n"          \
       "column per robot joint, named JOINT or q_JOINT (radians, metres). Writes t, the\n"         \
       "phase, q_JOINT... and every quantity of the manifest (positions, orientations,\n"          \
       "joints) under the column names of its demonstration N (default 0), so the file\n"          \
       "can be listed in /training/demonstrations as it is; quaternions keep their sign\n"         \
       "from row to row. Reports the recording's rate, jitter and gaps (steps above\n"             \
       "twice the median).\n"                                                                      \
       "\n"                                                                                        \
       "  --rate HZ      resample the joints linearly to this uniform rate first\n"                \
       "  --cutoff HZ    zero-phase low-pass of the joints (2nd-order Butterworth run\n"           \
       "                 forwards and backwards: gain 1/2 at HZ), after --rate\n"                  \
       "  --joint J=C    column C is joint J\n"                                                    \
       "  --ignore A,B   columns to leave out; any other column that is no joint is an\n"          \
       "                 error\n"                                                                  \
       "  --time-column T  the time column\n"                                                      \
       "  --json         the report as one JSON object on stdout\n"                                \
       "\n"                                                                                        \
       "Warns (stderr) on joints beyond their limits (by 0.05 rad) and on a rate that is\n"        \
       "not the task's 1/execution.dt. Exit 0 written, 2 bad input (nothing written).")            \
   SEGUE_COMMAND(bench,                                                                            \
                 "Time the control step of a task and count its heap allocations.\n"               \
                 "\n"                                                                              \
                 "usage: segue bench MANIFEST --model MODEL [--steps N] [--variables FILE]\n"      \
                 "                   [--json]\n"                                                   \
                 "\n"                                                                              \
                 "example: segue bench samples/pick_and_place/teacher_diagonal.json --model "      \
                 "teacher.model.json\n"                                                            \
                 "\n"                                                                              \
                 "Runs N control steps (default 20000), replaying the task from its start\n"       \
                 "each execution.steps, and reports the median, p99 and max step time (skills\n"   \
                 "through the plugin ABI, W(s), QP, integration) and the heap allocations per\n"   \
                 "step. Median and p99 come from a histogram of 0.5 % bins (within 0.25 %),\n"     \
                 "so any N runs in constant memory. --json: step_us_median, step_us_p99,\n"        \
                 "step_us_max, allocations_per_step. --variables FILE sets the manifest's\n"       \
                 "/variables.")                                                                    \
   SEGUE_COMMAND(check_plugin,                                                                     \
                 "Run the conformance suite on a plugin library (docs/conformance.md).\n"          \
                 "\n"                                                                              \
                 "usage: segue check-plugin LIB [--json] [--only-failed] [--skill ID]\n"           \
                 "                              [--config JSON]\n"                                 \
                 "                              [--timeout S] [--budget-us US] [--seed N]\n"       \
                 "\n"                                                                              \
                 "example: segue check-plugin build/plugins/libsegue_ds_mlp.so --only-failed\n"    \
                 "\n"                                                                              \
                 "  --json         one JSON object instead of the text report\n"                   \
                 "  --only-failed  report only FAILED, CRASHED and TIMEOUT checks\n"               \
                 "  --skill ID     run the skill checks for this skill only\n"                     \
                 "  --config JSON  create instances with this config, not the schema's examples\n" \
                 "  --timeout S    per-check time limit in seconds (default 5)\n"                  \
                 "  --budget-us US evaluate-time WARNING above this p99 (default 100)\n"           \
                 "  --seed N       seed of every random input (default 1)\n"                       \
                 "\n"                                                                              \
                 "Every check runs in its own child process. Exits 1 if a check FAILED, CRASHED\n" \
                 "or timed out, 2 on bad input, else 0.")                                          \
   SEGUE_COMMAND(fit,                                                                              \
                 "Learn a skill from demonstrations (the segue.fit/1 extension) and write it.\n"   \
                 "\n"                                                                              \
                 "usage: segue fit PLUGIN_ID DEMO.csv... -o SKILL.json [--config JSON|FILE]\n"     \
                 "                 [--columns A,B,...] [--time-column T] [--plugin-path P]...\n"   \
                 "                 [--json]\n"                                                     \
                 "\n"                                                                              \
                 "example: segue fit segue.ds_lpv demo0.csv demo1.csv -o skill.json\n"             \
                 "\n"                                                                              \
                 "  --config C      creation config (hyper-parameters, dim), inline or a file\n"   \
                 "  --columns A,..  the value columns, in channel order (default: all but time)\n" \
                 "  --time-column T the time column in seconds (default t, or time)\n"             \
                 "\n"                                                                              \
                 "Writes the learned config, which the skill's create() accepts. Exit 0 done,\n"   \
                 "2 bad input (demonstrations, config), 3 the plugin failed.")

namespace segue::cli {

using CommandFunction = int (*)(int argc, char **argv);

struct Command {
   const char     *name;
   const char     *help; // first line: summary
   CommandFunction run;
};

#define SEGUE_DECLARE_COMMAND(name, help) int cmd_##name(int argc, char **argv);
SEGUE_COMMANDS(SEGUE_DECLARE_COMMAND)
#undef SEGUE_DECLARE_COMMAND

#define SEGUE_COMMAND_ENTRY(name, help) Command{#name, help, &cmd_##name},
inline constexpr Command commands[] = {SEGUE_COMMANDS(SEGUE_COMMAND_ENTRY)};
#undef SEGUE_COMMAND_ENTRY

} // namespace segue::cli
