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
# 10 s noise presses, 36 turns over the workspace, the rate ladder's presses at up to 20 kHz),
# which under the sanitizers only repeat the Release run's physics at several times the cost; and
# Newcomer, which configures scratch CMake folders (it tests the scripts, not our code).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/lsan.supp" ctest --test-dir build-asan --output-on-failure -j"$JOBS" --timeout 900 -E '^(Findings|Issue2Slice|Newcomer|PandaFindings|PandaScenarios|FreeAxis|HybridNoise|Teleop|RateLadder)\.'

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

step "Fuzzing the scenario parser for ${FUZZ_SECONDS} s"
corpus=$(mktemp -d)
cp assets/scenarios/*.yaml "$corpus"/
for f in assets/scenarios/panda/*.yaml; do cp "$f" "$corpus/panda_$(basename "$f")"; done
[ -d tests/fuzz/corpus ] && cp tests/fuzz/corpus/* "$corpus"/ 2>/dev/null || true
# A crash, a sanitizer report or a leak fails CI. A timeout or out-of-memory does not, yet: yaml-cpp
# 0.7's own parser (YAML::LoadAll) takes minutes on some malformed 700-byte inputs the fuzzer finds
# (a known issue of forcelab's, in the README); the input is kept and named in the log.
artifacts=$(mktemp -d)
set +e
(cd build-asan && ./bin/fuzz_scenario -max_total_time="$FUZZ_SECONDS" -rss_limit_mb=2048 \
  -max_len=65536 -timeout=10 -artifact_prefix="$artifacts/" "$corpus")
fuzz_rc=$?
set -e
rm -rf "$corpus"
if [ "$fuzz_rc" -ne 0 ]; then
  if { compgen -G "$artifacts/timeout-*" || compgen -G "$artifacts/oom-*"; } >/dev/null &&
    ! { compgen -G "$artifacts/crash-*" || compgen -G "$artifacts/leak-*"; } >/dev/null; then
    echo "fuzz: a slow input in the YAML parser (not a crash): $(ls "$artifacts")"
  else
    echo "fuzz: failed (exit $fuzz_rc): $(ls "$artifacts")" >&2
    exit 1
  fi
fi
echo "fuzz: no crash in ${FUZZ_SECONDS} s"
rm -rf "$artifacts"
