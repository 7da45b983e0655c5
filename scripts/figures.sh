#!/usr/bin/env bash
# Regenerates the README's figures in docs/ from the shipped scenarios and sweeps:
#   docs/screenshot.png                            the default scenario's last frame (--screenshot)
#   docs/compare_presses.png                       forcelab compare of three presses
#   docs/replay_session.png                        a recorded session replayed with 4 strategies
#   docs/sweep_integral_kfi_kv.png                 assets/sweeps/integral_kfi_kv.yaml
#   docs/sweep_impact_kfp_stiffness.png            assets/sweeps/impact_kfp_stiffness.yaml
#   docs/sweep_proportional_kfp_torque_scale.png   assets/sweeps/proportional_kfp_torque_scale.yaml
#   docs/rate_ladder.png, docs/rate_ladder_panda.png  the 10 N press at 300 Hz to 20 kHz (ladder)
#   docs/python_press.png                          app/python/examples/press.py (the module)
# The runs go to out/figures (results.csv, logs, the sweeps' timings); each sweep prints its time.
#
#   scripts/figures.sh [BUILD_DIR] [NAME...]   (default: build, every figure; NAME: screenshot,
#                                               compare, replay, a sweep's name, e.g.
#                                               integral_kfi_kv, ladder or python)
# JOBS sets the sweeps' --jobs (default 2). Needs BUILD_DIR/bin/forcelab (the Release build).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
forcelab="$build/bin/forcelab"
[ -x "$forcelab" ] || { echo "figures: no $forcelab (build the forcelab target)" >&2; exit 1; }
JOBS=${JOBS:-2}
out=out/figures
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(screenshot compare replay integral_kfi_kv impact_kfp_stiffness
  proportional_kfp_torque_scale ladder python)
mkdir -p "$out" docs

for name in "${names[@]}"; do
  if [ "$name" = screenshot ]; then
    # The README's command: the desktop's layout, rendered offscreen through OSMesa at 1280x800.
    rm -rf "${out:?}/default"
    "$forcelab" --headless --scenario assets/scenarios/default.yaml --out "$out/default" \
      --screenshot docs/screenshot.png
    echo "figures: docs/screenshot.png"
  elif [ "$name" = compare ]; then
    for s in integral proportional impact; do
      rm -rf "${out:?}/$s"
      "$forcelab" --headless --scenario "assets/scenarios/$s.yaml" --out "$out/$s"
    done
    rm -rf "${out:?}/compare"
    "$forcelab" compare "$out/integral" "$out/proportional" "$out/impact" --out "$out/compare"
    cp "$out/compare/compare.png" docs/compare_presses.png
    echo "figures: docs/compare_presses.png"
  elif [ "$name" = python ]; then
    # The README's Python example, on Debian's python3 with the module this build made.
    PYTHONPATH="$build/python" /usr/bin/python3 app/python/examples/press.py docs/python_press.png
    echo "figures: docs/python_press.png"
  elif [ "$name" = ladder ]; then
    # The paper's argument made measurable (tests/app/test_rate_ladder.cpp checks the same runs):
    # the shipped 10 N press at rising control rates, physics at max(3 kHz, rate); one line per
    # rung (peak, final force, contact losses, mode switches) and one compare.png per arm.
    for arm in ddarm panda; do
      scenario=assets/scenarios/default.yaml
      [ "$arm" = panda ] && scenario=assets/scenarios/panda/integral.yaml
      runs=()
      for rate in 300 1000 3000 10000 20000; do
        physics=$((rate > 3000 ? rate : 3000))
        run="$out/ladder_${arm}/${rate}Hz"
        rm -rf "$run"
        "$forcelab" --headless --quiet --scenario "$scenario" --set rates.control=$rate \
          --set rates.physics=$physics --out "$run"
        runs+=("$run")
      done
      rm -rf "${out:?}/ladder_${arm}/compare"
      "$forcelab" compare "${runs[@]}" --out "$out/ladder_${arm}/compare"
      png=docs/rate_ladder.png
      [ "$arm" = panda ] && png=docs/rate_ladder_panda.png
      cp "$out/ladder_${arm}/compare/compare.png" "$png"
      /usr/bin/python3 - "$out/ladder_${arm}" "${runs[@]}" <<'PY'
import json, os, sys
cmp = json.load(open(os.path.join(sys.argv[1], "compare", "compare.json")))
print("| rate | peak | final | contact losses | mode switches |")
print("|---|---|---|---|---|")
for run in sys.argv[2:]:
    m = cmp["runs"][run] if "runs" in cmp else cmp[run]
    z = m["axes"]["z"] if "axes" in m else m["z"]
    summ = json.load(open(os.path.join(run, "summary.json")))
    final = z["steady_error"] + 10.0
    print("| %s | %.1f N | %.2f N | %d | %d |" % (os.path.basename(run), z["peak_force"], final,
          z["contact_losses"], summ["mode_switches"]))
PY
      echo "figures: $png"
    done
  elif [ "$name" = replay ]; then
    # The same hands on the same table: the shipped session (integral control, recorded in the
    # desktop app) replayed headless with its own strategy and with two others.
    session=assets/sessions/press_step_liftoff.yaml
    for s in integral impedance impact proportional; do
      rm -rf "${out:?}/replay_$s"
      # Exit 3: a safety stop (impedance control's, below) is a result here, not a failure.
      "$forcelab" --headless --scenario "$session" --set controller.type=$s \
        --out "$out/replay_$s" || [ $? -eq 3 ]
    done
    rm -rf "${out:?}/replay"
    "$forcelab" compare "$out/replay_integral" "$out/replay_impedance" "$out/replay_impact" \
      "$out/replay_proportional" --out "$out/replay"
    cp "$out/replay/compare.png" docs/replay_session.png
    echo "figures: docs/replay_session.png"
  else
    spec="assets/sweeps/$name.yaml"
    [ -f "$spec" ] || { echo "figures: no $spec" >&2; exit 1; }
    rm -rf "${out:?}/$name"
    start=$(date +%s.%N)
    "$forcelab" sweep "$spec" --out "$out/$name" --jobs "$JOBS"
    end=$(date +%s.%N)
    cp "$out/$name/map.png" "docs/sweep_$name.png"
    printf 'figures: docs/sweep_%s.png (%s points, %.0f s at --jobs %s)\n' "$name" \
      "$("$forcelab" sweep "$spec" --points)" "$(awk "BEGIN{print $end - $start}")" "$JOBS"
  fi
done
