#!/usr/bin/env bash
# Builds forcelab and passes every test: the Release build with every test (GUI tests under Xvfb),
# the Slurm test (a one-node cluster on localhost runs a sharded sweep), the tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer, the threaded tests under ThreadSanitizer, and the
# scenario-parser fuzzer for a fixed time from the shipped scenarios.
# Run scripts/setup.sh first (the README's test command does both).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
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
# Everything is built with ASan/UBSan and coverage instrumentation for libFuzzer (fuzzer-no-link),
# so one build runs the tests under the sanitizers and fuzzes the scenario parser. Line tables are
# all the sanitizers' reports need (file:line in every frame), and lighter to build than full
# debug info.
SAN_FLAGS="-O2 -gline-tables-only -DNDEBUG"
CC=clang CXX=clang++ ./scripts/configure.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$SAN_FLAGS" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$SAN_FLAGS" \
  -DFORCELAB_SANITIZE="address;undefined" -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
  -DFORCELAB_FUZZ=ON -DFORCELAB_BUILD_BENCH=OFF -DFORCELAB_BUILD_UI=OFF
cmake --build build-asan -j"$JOBS"
# Every test again, except: the long physics suites (the paper's findings, Issue2Slice, the
# Panda's findings and shipped scenarios, the free-axis law over 5 850 poses, the hybrid switch's
# 10 s noise presses, 36 turns over the workspace, the rate ladder's presses at up to 20 kHz, a full
# 256 Ki-sample session record replayed), which under the sanitizers only repeat the Release run's
# physics at several times the cost; and Newcomer, which configures scratch CMake folders (it tests
# the scripts, not our code).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 900 -E '^(Findings|Issue2Slice|Newcomer|PandaFindings|PandaScenarios|FreeAxis|HybridNoise|Teleop|RateLadder|LongSession)\.'

step "ThreadSanitizer (threaded tests)"
# Only the program and the test program of its threads (tests/threads/); GCC's -g1 is its line
# tables.
TSAN_FLAGS="-O2 -g1 -DNDEBUG"
./scripts/configure.sh build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORCELAB_SANITIZE=thread \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$TSAN_FLAGS" -DCMAKE_C_FLAGS_RELWITHDEBINFO="$TSAN_FLAGS" \
  -DFORCELAB_BUILD_BENCH=OFF -DFORCELAB_BUILD_UI=OFF
cmake --build build-tsan -j"$JOBS" --target forcelab forcelab_tests_threads
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build-tsan --output-on-failure --timeout 600 \
  -R '^(SpscQueue|TripleBuffer|TelemetryRing|PeriodicThread|StopSignals|Histogram|Realtime|SweepRunner)'

step "Fuzzing the parsers, ${FUZZ_SECONDS} s each"
# One libFuzzer target per parser (tests/fuzz/fuzz_NAME.cpp), each from a corpus of the files it
# reads (fuzz_corpus_NAME below). A crash, a sanitizer report, a leak, a timeout (one input over
# 10 s) or an out-of-memory (2 GB) fails CI; the input is kept in the log's folder and named. Add a
# target: its source, a fuzz_corpus_NAME function, and its name in FUZZ_TARGETS.
FUZZ_TARGETS=${FUZZ_TARGETS:-scenario}
fuzz_corpus_scenario() {
  cp assets/scenarios/*.yaml "$1"/
  for f in assets/scenarios/panda/*.yaml; do cp "$f" "$1/panda_$(basename "$f")"; done
  cp assets/sessions/*.yaml "$1"/
  for f in tests/fuzz/corpus/*; do [ -f "$f" ] && cp "$f" "$1"/; done
}
fuzz_failed=""
for target in $FUZZ_TARGETS; do
  corpus=$(mktemp -d)
  artifacts=$(mktemp -d)
  "fuzz_corpus_$target" "$corpus"
  set +e
  (cd build-asan && "./bin/fuzz_$target" -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 \
    -max_len=65536 -timeout=10 -artifact_prefix="$artifacts/" "$corpus")
  rc=$?
  set -e
  rm -rf "$corpus"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz_$target: failed (exit $rc; crash, sanitizer report, leak, timeout or out-of-memory): $artifacts: $(ls "$artifacts")" >&2
    fuzz_failed="$fuzz_failed $target"
  else
    echo "fuzz_$target: nothing found in ${FUZZ_SECONDS} s"
    rm -rf "$artifacts"
  fi
done
[ -z "$fuzz_failed" ] || { echo "fuzz: failed:$fuzz_failed" >&2; exit 1; }
