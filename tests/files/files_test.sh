#!/usr/bin/env bash
# Files and inputs that must not be turned against the user (docs/robustness.md, docs/outputs.md),
# through the real `segue` binary: planted symlinks, device nodes and FIFOs at -o, two runs into one
# folder, a kill between renames, a full disk, a signal mid-write, FIFOs and huge files as inputs.
# Faults come from tests/support/fail_io.c (LD_PRELOAD) and from ulimit -f; device nodes are made
# with mknod in the work folder (never the real /dev).
#
# usage: files_test.sh SEGUE SHIM SAMPLES_DIR WORK_DIR CASE
set -uo pipefail
segue=$1 shim=$2 samples=$3 work=$4/$5 case=$5
rm -rf "$work" && mkdir -p "$work"
pouring=$samples/pouring
pick=$samples/pick_and_place
failures=0
# Under ASan (SEGUE_SANITIZE=1) the preloaded shim comes before the sanitizer's runtime, which it
# tolerates when told; an address-space limit (ulimit -v) cannot hold ASan's shadow memory.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0"
sanitized=${SEGUE_SANITIZE:-0}
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A short run of the pouring sample with the manual weights (0.2 s): setup $1, into folder $2.
run() { (cd "$pouring" && exec "$segue" run pouring_diagonal.json --manual --variables "setups/$1.json" -o "$2" --quiet); }
# A run whose exit says it finished (0: checks pass, 1: a check failed: both wrote the folder).
expect_run() { local code=0; run "$@" || code=$?; [ "$code" -le 1 ] || fail "segue run $1 -> $2: exit $code"; }
generate() { "$segue" generate "$pick/generated_diagonal.json" --profile "${2:-$pick/data/demo_single.csv}" -o "$1" --quiet; }
# The same, as a command line for `timeout` (a FIFO profile would hang today's host).
generate_argv=("$segue" generate "$pick/generated_diagonal.json" -o "$work/g.csv" --quiet --profile)
# exit 2 with a one-line message naming $2 (inputs that could hang run under `timeout`).
expect_refused() {
   local what=$1 name=$2 code=0
   shift 2
   "$@" > "$work/out.txt" 2> "$work/err.txt" || code=$?
   [ "$code" = 2 ] || fail "$what: exit $code, expected 2 ($(head -c 300 "$work/err.txt"))"
   [ "$(wc -l < "$work/err.txt")" = 1 ] || fail "$what: not one line: $(head -c 300 "$work/err.txt")"
   grep -qF -- "$name" "$work/err.txt" || fail "$what: the message does not name $name: $(cat "$work/err.txt")"
}
# The folder $1 is entirely the run of setup $2's reference ($work/ref_$2).
whole_run_of() { cmp -s "$1/trajectory.csv" "$work/ref_$2/trajectory.csv" && cmp -s "$1/metrics.json" "$work/ref_$2/metrics.json"; }
# metrics.json names the manifest; the references must match byte for byte (same manifest path).
references() { for s in "$@"; do expect_run "$s" "$work/ref_$s"; done; }
no_temporaries() { local left; left=$(find "$1" -name '*.tmp*'); [ -z "$left" ] || fail "temporaries left: $left"; }

case $case in
symlink_at_temporary)
   # Today's temporary was "<file>.tmp.<pid>": a symlink planted there made segue write through it.
   # A subshell's $BASHPID is the pid segue gets by exec.
   echo precious > "$work/victim"
   mkdir "$work/out_D"
   (ln -s "$work/victim" "$work/out_D/trajectory.csv.tmp.$BASHPID"
    ln -s "$work/victim" "$work/out_D.tmp.$BASHPID"
    cd "$pouring" && exec "$segue" run pouring_diagonal.json --manual --variables setups/new_0.json -o "$work/out_D" --quiet) || true
   [ "$(cat "$work/victim")" = precious ] || fail "segue run wrote through a symlink planted at its temporary"
   (ln -s "$work/victim" "$work/g.csv.tmp.$BASHPID"; exec "$segue" generate "$pick/generated_diagonal.json" \
      --profile "$pick/data/demo_single.csv" -o "$work/g.csv" --quiet) || true
   [ "$(cat "$work/victim")" = precious ] || fail "segue generate wrote through a symlink planted at its temporary"
   ;;
symlink_at_output)
   echo precious > "$work/victim"
   ln -s "$work/victim" "$work/link.csv"
   expect_refused "generate -o SYMLINK" "$work/link.csv" generate "$work/link.csv"
   [ -L "$work/link.csv" ] && [ "$(cat "$work/victim")" = precious ] || fail "generate -o SYMLINK replaced the link or its target"
   mkdir "$work/elsewhere" && echo mine > "$work/elsewhere/trajectory.csv"
   ln -s "$work/elsewhere" "$work/run_link"
   expect_refused "run -o SYMLINK" "$work/run_link" run new_0 "$work/run_link"
   expect_refused "run -o SYMLINK/" "$work/run_link" run new_0 "$work/run_link/"
   [ "$(cat "$work/elsewhere/trajectory.csv")" = mine ] || fail "run -o SYMLINK wrote into the link's target"
   ;;
device_at_output)
   mknod "$work/null" c 1 3 || { echo "SKIP: mknod not permitted"; exit 0; }
   expect_refused "generate -o DEVICE" "$work/null" generate "$work/null"
   [ -c "$work/null" ] || fail "generate -o DEVICE replaced the device node"
   expect_refused "run -o DEVICE" "$work/null" run new_0 "$work/null"
   [ -c "$work/null" ] || fail "run -o DEVICE replaced the device node"
   # segue train checks -o before it trains (a refusal after minutes of training helps nobody)
   expect_refused "train -o DEVICE" "$work/null" timeout 10 "$segue" train "$pick/teacher_diagonal.json" -o "$work/null" --quiet
   [ -c "$work/null" ] || fail "train -o DEVICE replaced the device node"
   ;;
fifo_at_output)
   mkfifo "$work/pipe"
   expect_refused "generate -o FIFO" "$work/pipe" generate "$work/pipe"
   [ -p "$work/pipe" ] || fail "generate -o FIFO replaced the FIFO"
   ;;
foreign_folder_at_output)
   # A folder with files a run does not write (here: a user's notes) is not a run folder to replace.
   mkdir "$work/mine" && echo notes > "$work/mine/notes.txt"
   expect_refused "run -o FOLDER-WITH-OTHER-FILES" "$work/mine" run new_0 "$work/mine"
   [ "$(ls "$work/mine")" = notes.txt ] || fail "run -o FOLDER changed a folder it does not own"
   ;;
concurrent_runs)
   # Run A pauses 2 s right after its first rename into out_D; run B goes from start to end in that
   # time. Per-file renames (today) leave B's trajectory.csv with A's metrics.json.
   references new_0 new_1
   (export LD_PRELOAD=$shim SEGUE_TEST_RENAME_TO=/out_D SEGUE_TEST_RENAME_DO=sleep_after SEGUE_TEST_RENAME_SECONDS=2
    run new_0 "$work/out_D") > /dev/null 2>&1 &
   a=$!
   sleep 0.6
   expect_run new_1 "$work/out_D"
   wait $a
   whole_run_of "$work/out_D" new_0 || whole_run_of "$work/out_D" new_1 ||
      fail "two concurrent runs into one folder mixed their files"
   no_temporaries "$work"
   ;;
kill_between_renames)
   references new_0 new_1
   expect_run new_0 "$work/out_D"
   code=0
   (export LD_PRELOAD=$shim SEGUE_TEST_RENAME_TO=/out_D SEGUE_TEST_RENAME_DO=kill; run new_1 "$work/out_D") || code=$?
   [ "$code" = 137 ] || fail "the shim did not kill segue run (exit $code)"
   whole_run_of "$work/out_D" new_0 || whole_run_of "$work/out_D" new_1 ||
      fail "a kill between renames left a folder of two runs"
   # What SIGKILL leaves (the previous run, exchanged out) goes with the next commit of out_D once
   # it is over a minute old and no process holds it.
   stale=$(find "$work" -maxdepth 1 -name 'out_D.tmp-*')
   [ -n "$stale" ] || fail "expected the killed run's temporary folder"
   touch -d '2 minutes ago' $stale
   expect_run new_0 "$work/out_D"
   no_temporaries "$work"
   # The same for a single file: a segue generate killed while its temporary is written.
   (export LD_PRELOAD=$shim SEGUE_TEST_RENAME_TO=/g.csv SEGUE_TEST_RENAME_DO=sleep_before SEGUE_TEST_RENAME_SECONDS=5
    exec "${generate_argv[@]}" "$pick/data/demo_single.csv") > /dev/null 2>&1 &
   pid=$!
   sleep 1
   kill -KILL $pid
   wait $pid 2> /dev/null
   stale=$(find "$work" -maxdepth 1 -name 'g.csv.tmp-*')
   [ -n "$stale" ] || fail "expected the killed generate's temporary file"
   touch -d '2 minutes ago' $stale
   "${generate_argv[@]}" "$pick/data/demo_single.csv" || fail "segue generate after a kill: exit $?"
   no_temporaries "$work"
   ;;
no_rename_exchange)
   # A file system without RENAME_EXCHANGE: the old folder goes aside, the new one in, the old one away.
   references new_0 new_1
   expect_run new_0 "$work/out_D"
   LD_PRELOAD=$shim SEGUE_TEST_NO_EXCHANGE=1 expect_run new_1 "$work/out_D"
   whole_run_of "$work/out_D" new_1 || fail "without RENAME_EXCHANGE the new run did not replace the old one"
   left=$(find "$work" -name '*.old-*' -o -name '*.tmp*')
   [ -z "$left" ] || fail "left behind: $left"
   ;;
dot_output)
   # -o . replaces the current folder as a whole; the temporary and the lock go beside it.
   references new_1
   mkdir "$work/here"
   for setup in new_0 new_1; do
      code=0
      (cd "$work/here" && exec "$segue" run "$pouring/pouring_diagonal.json" --manual --variables "$pouring/setups/$setup.json" -o . --quiet) || code=$?
      [ "$code" -le 1 ] || fail "run -o . ($setup): exit $code"
   done
   [ "$(ls -A "$work/here")" = "$(printf 'metrics.json\ntrajectory.csv')" ] || fail "-o . holds: $(ls -A "$work/here")"
   cmp -s "$work/here/trajectory.csv" "$work/ref_new_1/trajectory.csv" || fail "-o . does not hold the second run"
   ;;
rename_fails)
   references new_0
   expect_run new_0 "$work/out_D"
   expect_refused "a failing rename" "$work/out_D" env LD_PRELOAD="$shim" SEGUE_TEST_RENAME_TO=/out_D \
      SEGUE_TEST_RENAME_DO=fail bash -c "cd '$pouring' && exec '$segue' run pouring_diagonal.json --manual --variables setups/new_1.json -o '$work/out_D' --quiet"
   whole_run_of "$work/out_D" new_0 || fail "a failed rename changed the previous run folder"
   no_temporaries "$work"
   ;;
full_disk)
   # ulimit -f (blocks of 1 KiB): trajectory.csv (480 KiB) cannot be written; segue must report it
   # (exit 2, not killed by SIGXFSZ) and leave neither a folder nor a temporary.
   expect_refused "ulimit -f 64" "$work/fresh" bash -c "ulimit -f 64; cd '$pouring' && exec '$segue' run pouring_diagonal.json --manual --variables setups/new_0.json -o '$work/fresh' --quiet"
   [ ! -e "$work/fresh" ] || fail "a full disk left a half output folder: $(ls -A "$work/fresh")"
   no_temporaries "$work"
   # The disk fills after trajectory.csv: metrics.json fails. The previous run stays whole.
   references new_0
   expect_run new_0 "$work/out_D"
   expect_refused "disk full after 463000 bytes" "$work/out_D" env LD_PRELOAD="$shim" SEGUE_TEST_WRITE_LIMIT=463000 \
      bash -c "cd '$pouring' && exec '$segue' run pouring_diagonal.json --manual --variables setups/new_1.json -o '$work/out_D' --quiet"
   whole_run_of "$work/out_D" new_0 || fail "a full disk changed the previous run folder"
   expect_refused "disk full after 463000 bytes, new folder" "$work/new_D" env LD_PRELOAD="$shim" SEGUE_TEST_WRITE_LIMIT=463000 \
      bash -c "cd '$pouring' && exec '$segue' run pouring_diagonal.json --manual --variables setups/new_1.json -o '$work/new_D' --quiet"
   [ ! -e "$work/new_D" ] || fail "a full disk left a half output folder: $(ls -A "$work/new_D")"
   no_temporaries "$work"
   ;;
free_space)
   # statvfs says 100 kB free: the run is refused before it starts.
   expect_refused "100 kB free" "not enough free space" env LD_PRELOAD="$shim" SEGUE_TEST_FREE_BYTES=100000 \
      bash -c "cd '$pouring' && exec '$segue' run pouring_diagonal.json --manual --variables setups/new_0.json -o '$work/out_D' --quiet"
   [ ! -e "$work/out_D" ] || fail "a refused run left a folder"
   expect_refused "train, 100 kB free" "not enough free space" env LD_PRELOAD="$shim" SEGUE_TEST_FREE_BYTES=100000 \
      timeout 10 "$segue" train "$pick/teacher_diagonal.json" -o "$work/m.json" --quiet
   [ ! -e "$work/m.json" ] || fail "a refused training left a model file"
   ;;
signal_mid_write)
   # SIGTERM while the output is being committed (the shim holds the rename 3 s): the temporaries go.
   (export LD_PRELOAD=$shim SEGUE_TEST_RENAME_TO=/out_D SEGUE_TEST_RENAME_DO=sleep_before SEGUE_TEST_RENAME_SECONDS=3
    exec "$segue" run "$pouring/pouring_diagonal.json" --manual --variables "$pouring/setups/new_0.json" -o "$work/out_D" --quiet) > /dev/null 2>&1 &
   pid=$!
   sleep 1
   kill -TERM $pid
   code=0
   wait $pid || code=$?
   [ "$code" = 143 ] || fail "SIGTERM: exit $code, expected 143"
   no_temporaries "$work"
   [ ! -e "$work/out_D" ] || fail "SIGTERM left an output folder: $(ls -A "$work/out_D")"
   ;;
fifo_input)
   mkfifo "$work/fifo"
   expect_refused "validate FIFO" "$work/fifo" timeout 20 "$segue" validate "$work/fifo"
   expect_refused "--variables FIFO" "$work/fifo" timeout 20 "$segue" validate "$pouring/pouring_diagonal.json" --variables "$work/fifo"
   expect_refused "generate --profile FIFO" "$work/fifo" timeout 20 "${generate_argv[@]}" "$work/fifo"
   sed "s#\"robots/#\"$work/robots/#" "$pouring/pouring_diagonal.json" > "$work/pouring.json"
   robot=$(grep -o "$work/robots/[^\"]*" "$work/pouring.json" | head -1)
   mkdir -p "$(dirname "$robot")" && mkfifo "$robot"
   expect_refused "robot FIFO" "$robot" timeout 20 "$segue" validate "$work/pouring.json" --variables "$pouring/setups/new_0.json"
   ;;
huge_input)
   # A 300 MB sparse file (no disk used) and /dev/zero (only read): refused at fstat, at once.
   truncate -s 300M "$work/big.json"
   start=$(date +%s%N)
   expect_refused "validate 300 MB" "$work/big.json" timeout 20 "$segue" validate "$work/big.json"
   expect_refused "--variables 300 MB" "$work/big.json" timeout 20 "$segue" validate "$pouring/pouring_diagonal.json" --variables "$work/big.json"
   truncate -s 300M "$work/big.csv"
   expect_refused "generate --profile 300 MB" "$work/big.csv" timeout 20 "${generate_argv[@]}" "$work/big.csv"
   elapsed=$((($(date +%s%N) - start) / 1000000))
   [ "$elapsed" -lt 3000 ] || fail "refusing three huge inputs took $elapsed ms"
   # /dev/zero: a bounded address space so that a host reading it to the end dies, not the machine.
   limit="ulimit -v 1500000;"
   [ "$sanitized" = 1 ] && limit=""
   expect_refused "validate /dev/zero" /dev/zero timeout 20 bash -c "$limit exec '$segue' validate /dev/zero"
   ;;
many_skills)
   # validate of 2000 copies of the gripper skill (tools/many_skills.py, docs/robustness.md "Many
   # skills"): the layout once held Π and P as dense n_z × n_z matrices (2.35 GB at n_z ≈ 12 000);
   # in a 1.5 GB address space a layout quadratic in the skills cannot be built.
   /usr/bin/python3 "$samples/../tools/many_skills.py" 2000 "$work/many.json" || fail "tools/many_skills.py failed"
   limit="ulimit -v 1500000;"
   [ "$sanitized" = 1 ] && limit=""
   code=0
   timeout 120 bash -c "$limit exec '$segue' validate '$work/many.json' --json" > "$work/out.txt" 2> "$work/err.txt" || code=$?
   [ "$code" = 0 ] || fail "validate of 2000 skills: exit $code ($(head -c 300 "$work/err.txt"))"
   grep -qF '"skills":2003' "$work/out.txt" || fail "validate of 2000 skills: $(head -c 300 "$work/out.txt")"
   ;;
*) echo "unknown case $case"; exit 2 ;;
esac
[ "$failures" = 0 ] && echo "ok: $case"
exit $((failures > 0))
