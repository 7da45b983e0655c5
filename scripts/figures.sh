#!/usr/bin/env bash
# Regenerates the README's figures in docs/ from the shipped scenarios and sweeps:
#   docs/compare_presses.png                       forcelab compare of three presses
#   docs/replay_session.png                        a recorded session replayed with 4 strategies
#   docs/sweep_integral_kfi_kv.png                 assets/sweeps/integral_kfi_kv.yaml
#   docs/sweep_impact_kfp_stiffness.png            assets/sweeps/impact_kfp_stiffness.yaml
#   docs/sweep_proportional_kfp_torque_scale.png   assets/sweeps/proportional_kfp_torque_scale.yaml
#   docs/python_press.png                          app/python/examples/press.py (the module)
# The runs go to out/figures (results.csv, logs, the sweeps' timings); each sweep prints its time.
#
#   scripts/figures.sh [BUILD_DIR] [NAME...]   (default: build, every figure; NAME: compare,
#                                               replay, python or a sweep's name, e.g.
#                                               integral_kfi_kv)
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
[ ${#names[@]} -gt 0 ] || names=(compare replay integral_kfi_kv impact_kfp_stiffness
  proportional_kfp_torque_scale python)
mkdir -p "$out" docs

for name in "${names[@]}"; do
  if [ "$name" = compare ]; then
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
