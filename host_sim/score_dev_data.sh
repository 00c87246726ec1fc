#!/usr/bin/env bash
# Replays every labelled dev sequence of ../shared/data through the firmware
# app (loom_sim replay, default parameters unless given) and scores each
# detections.csv with ../shared/tools/score_events.py, then the totals.
#   host_sim/score_dev_data.sh [extra loom_sim replay options, e.g. --feature orb]
# Needs build/release/bin/loom_sim (host_sim/run_demo.sh builds it).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="${LOOM_DATA_DIR:-$repo/../shared/data}"
tools="${LOOM_TOOLS_DIR:-$repo/../shared/tools}"
sim="$repo/build/release/bin/loom_sim"
out="${LOOM_SCORE_OUT:-$repo/build/dev-scores}"
[[ -x "$sim" ]] || { echo "score_dev_data: build $sim first (host_sim/run_demo.sh)" >&2; exit 2; }
[[ -d "$data" ]] || { echo "score_dev_data: no dev data at $data: skipped"; exit 0; }
events=0 detected=0 false_alarms=0
for seq in himax/test_2 himax/test_10 himax/test_15 himax/test_23 zurich/DSCN2571 zurich/GOPR0200; do
  [[ -f "$data/$seq/labels.txt" ]] || continue
  name="${seq//\//_}"
  mkdir -p "$out"
  # The replay's report (memory map, budgets) goes to a log beside its outputs.
  "$sim" replay --recording "$data/$seq" --out "$out/$name" --no-pictures "$@" > "$out/$name.log" 2>&1 ||
    { cat "$out/$name.log" >&2; exit 1; }
  line=$(python3 "$tools/score_events.py" "$data/$seq" "$out/$name/detections.csv")
  echo "$seq $line"
  e=$(sed -E 's/.*events=([0-9]+).*/\1/' <<<"$line")
  d=$(sed -E 's/.*detected=([0-9]+).*/\1/' <<<"$line")
  f=$(sed -E 's/.*false_alarms=([0-9]+).*/\1/' <<<"$line")
  events=$((events + e)) detected=$((detected + d)) false_alarms=$((false_alarms + f))
done
echo "total events=$events detected=$detected false_alarms=$false_alarms"
