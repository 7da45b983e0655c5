#!/usr/bin/env bash
# Builds forcelab and passes every test: the Release build with every test (GUI tests under Xvfb),
# the Slurm test (a one-node cluster on localhost runs a sharded sweep), the tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer, the threaded tests under ThreadSanitizer, and the
# parsers' fuzzers (the scenario's, then each other parser's) for a fixed time from the shipped
# files.
# Run scripts/setup.sh first (the README's test command does both).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
FUZZ_SECONDS=${FUZZ_SECONDS:-30}
step() { printf '\n=== %s\n' "$*"; }
# Every build folder is configured through scripts/configure.sh: it keeps the generator a folder
# was made with (the README's build command uses CMake's default, this script Ninja).

step "Release build"
./scripts/configure.sh build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$JOBS"

step "Tests (Release)"
# A virtual X display for the window tests (the OSMesa tests need none).
XVFB_PID=""
if [ -z "${DISPLAY:-}" ] && command -v Xvfb >/dev/null; then
  for n in $(seq 91 120); do
    [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] && continue
    Xvfb ":$n" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
    XVFB_PID=$!
    export DISPLAY=":$n"
    break
  done
  sleep 1
fi
cleanup() { [ -n "$XVFB_PID" ] && kill "$XVFB_PID" 2>/dev/null || true; }
trap cleanup EXIT
run_ctest() { ctest "$@"; }
run_ctest --test-dir build --output-on-failure -j"$JOBS" --timeout 600

step "Scenarios as tests: forcelab test assets (every shipped scenario's expect: block)"
# Once, in the Release build: every shipped scenario states what it shows (README, "Scenarios as
# tests"); the JUnit file stays in the build folder for a CI system to publish.
build/bin/forcelab test assets --jobs "$JOBS" --junit build/forcelab-test.xml

step "Slurm: a one-node cluster runs a sharded sweep, merged = local"
scripts/test-slurm.sh build  # skips (exit 0) without root or without munge and Slurm

step "AddressSanitizer + UndefinedBehaviorSanitizer (clang; the same build serves the fuzzer)"
# Everything is built with ASan/UBSan, and the program's libraries also with coverage
# instrumentation for libFuzzer (FORCELAB_FUZZ: fuzzer-no-link), so one build runs the tests under
# the sanitizers and fuzzes the parsers. Line tables are all the sanitizers' reports need
# (file:line in every frame), and lighter to build than full debug info. Not built here: the UI
# (its window tests need the Release run's display), the benchmarks, the Python module (its tests
# ran in the Release stage; under ASan the interpreter would need the runtime preloaded), and the
# long physics suites (FORCELAB_LONG_TESTS, tests/CMakeLists.txt), which would only repeat the
# Release run's physics at several times its cost.
SAN_FLAGS="-O2 -gline-tables-only -DNDEBUG"
CC=clang CXX=clang++ ./scripts/configure.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$SAN_FLAGS" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$SAN_FLAGS" \
  -DFORCELAB_SANITIZE="address;undefined" -DFORCELAB_FUZZ=ON -DFORCELAB_BUILD_BENCH=OFF \
  -DFORCELAB_BUILD_UI=OFF -DFORCELAB_BUILD_PYTHON=OFF -DFORCELAB_LONG_TESTS=OFF
cmake --build build-asan -j"$JOBS"
# Every test built here again, except the long suites that share a file with short ones: the
# Panda's shipped scenarios, the hybrid switch's 10 s noise presses, 36 turns over the workspace, a
# full 256 Ki-sample session record replayed, a power-up compared over every plant difference, and
# a progress line over a pseudo-terminal's whole run.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp":print_suppressions=0 ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 900 \
  -E '^(PandaScenarios|HybridNoise|Teleop|LongSession)\.|^PowerUp\.AnyDifferenceInThePlantPowersUpAfresh$|^ExpectTest\.ProgressOnATerminalOnlyNeverIntoAPipeOrAFile$'

step "ThreadSanitizer (threaded tests)"
# Only the program and the test program of its threads (tests/threads/); GCC's -g1 is its line
# tables.
TSAN_FLAGS="-O2 -g1 -DNDEBUG"
./scripts/configure.sh build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORCELAB_SANITIZE=thread \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$TSAN_FLAGS" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$TSAN_FLAGS" \
  -DFORCELAB_BUILD_BENCH=OFF -DFORCELAB_BUILD_UI=OFF
cmake --build build-tsan -j"$JOBS" --target forcelab forcelab_tests_threads
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build-tsan --output-on-failure --timeout 600 \
  -R '^(SpscQueue|TripleBuffer|TelemetryRing|LogRing|PeriodicThread|StopSignals|Histogram|Realtime|SweepRunner)'

step "Fuzzing the parsers, ${FUZZ_SECONDS} s each"
# One libFuzzer target per parser (tests/fuzz/fuzz_NAME.cpp), each from a corpus of the files it
# reads (fuzz_corpus_NAME below; the log reader's and the shard's are the outputs of short runs of
# the program itself). A crash, a sanitizer report, a leak, a timeout (one input over 10 s) or an
# out-of-memory (2 GB) fails CI; the input is kept in the log's folder and named. Every YAML the
# program reads goes through one bounded reader (app/config/yaml_load), so a slow YAML input is a
# failure like any other. Add a target: its source, a fuzz_corpus_NAME function, and its name in
# FUZZ_TARGETS. The leaks of third-party libraries the test stage suppresses (urdfdom's reference
# cycle on a looped URDF, which the URDF target's mutations make) are not forcelab's either.
FUZZ_TARGETS=${FUZZ_TARGETS:-scenario urdf mapping virtual_pad sweep_spec set log shard}
work=$(mktemp -d)
build-asan/bin/forcelab --headless --quiet --scenario assets/scenarios/default.yaml --no-expect \
  --set duration=0.2 --out "$work/run" >/dev/null
build-asan/bin/forcelab sweep tests/sweeps/slurm_small.yaml --set duration=0.1 --shard 0/2 \
  --out "$work/shard" 2>/dev/null
seed() {  # seed DIR FILE...: copies the files into a corpus, named by their paths
  local d=$1
  shift
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$d/$(echo "$f" | tr / _)"; done
  return 0
}
fuzz_corpus_scenario() {
  seed "$1" assets/scenarios/*.yaml assets/scenarios/panda/*.yaml assets/sessions/*.yaml \
    tests/fuzz/corpus/*
}
fuzz_corpus_urdf() { seed "$1" assets/arms/*.urdf; }
fuzz_corpus_mapping() { seed "$1" assets/mappings/*.yaml; }
fuzz_corpus_virtual_pad() { seed "$1" assets/sessions/*.pad; }
fuzz_corpus_sweep_spec() { seed "$1" assets/sweeps/*.yaml tests/sweeps/*.yaml; }
fuzz_corpus_set() { seed "$1" tests/fuzz/corpus-set/*; }
fuzz_corpus_log() { seed "$1" "$work/run/log.csv"; }
fuzz_corpus_shard() { seed "$1" "$work/shard/shard.json" "$work/shard/shard.csv"; }
# The targets run in batches of $JOBS (each fuzzer is one process on one core), each for the full
# ${FUZZ_SECONDS} s; their results are read in FUZZ_TARGETS' order.
fuzz_one() {  # fuzz_one TARGET: runs it on its corpus; its exit code in $work/fuzz-TARGET.rc
  local target=$1 corpus artifacts rc
  corpus=$(mktemp -d)
  artifacts=$(mktemp -d)
  "fuzz_corpus_$target" "$corpus"
  (cd build-asan && LSAN_OPTIONS=suppressions="$PWD/../tests/lsan.supp" "./bin/fuzz_$target" \
    -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 -max_len=65536 -timeout=10 \
    -artifact_prefix="$artifacts/" "$corpus") >"$work/fuzz-$target.log" 2>&1
  rc=$?
  rm -rf "$corpus"
  echo "$artifacts" >"$work/fuzz-$target.artifacts"
  echo "$rc" >"$work/fuzz-$target.rc"
}
set +e
batch=()
for target in $FUZZ_TARGETS; do
  fuzz_one "$target" &
  batch+=($!)
  if [ "${#batch[@]}" -ge "$JOBS" ]; then
    wait "${batch[@]}"  # this batch's fuzzers only (the display server is a child too)
    batch=()
  fi
done
[ "${#batch[@]}" -eq 0 ] || wait "${batch[@]}"
set -e
fuzz_failed=""
for target in $FUZZ_TARGETS; do
  rc=$(cat "$work/fuzz-$target.rc" 2>/dev/null || echo 1)
  artifacts=$(cat "$work/fuzz-$target.artifacts" 2>/dev/null || echo "")
  if [ "$rc" -ne 0 ]; then
    tail -n 40 "$work/fuzz-$target.log" >&2
    echo "fuzz_$target: failed (exit $rc; crash, sanitizer report, leak, timeout or out-of-memory): $artifacts: $(ls "$artifacts" 2>/dev/null)" >&2
    fuzz_failed="$fuzz_failed $target"
  else
    echo "fuzz_$target: $(grep -o 'Done [0-9]* runs' "$work/fuzz-$target.log" || echo nothing found) in ${FUZZ_SECONDS} s, nothing found"
    rm -rf "$artifacts"
  fi
done
rm -rf "$work"
[ -z "$fuzz_failed" ] || { echo "fuzz: failed:$fuzz_failed" >&2; exit 1; }
