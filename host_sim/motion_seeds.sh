#!/usr/bin/env bash
# Scores the default motion detector and tracker (the firmware app, through
# loom_sim motion-eval) over several rendered intruder seeds and on vtest_a,
# and prints per seed, the mean and the worst (docs/moving-obstacles.md,
# "Scores over seeds").
#
#   host_sim/motion_seeds.sh [--seeds "1 2 3 4 5"] [--sequences N] [--textures DATA_DIR]
#                            [--out DIR] [--bin loom_sim] [--static] [--jobs 2]
#                            [--eval-options "--two-interval 0 --lk-min-window-px 15"]
#
# --textures DATA_DIR: the folder whose textures/ the renderer reads; an empty
# folder gives the procedural textures. Default ../shared/data.
# --static also renders and replays the static-scene variant of each seed
# (confirmed track ids over a scene with no mover; target 0).
# --eval-options: passed to loom_sim motion-eval (detector switches, to score
# one change at a time).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
seeds="1 2 3 4 5"
sequences=24
data="$here/../shared/data"
out="${TMPDIR:-/tmp}/loom_motion_seeds"
bin="$here/build/release/bin/loom_sim"
static=0
jobs=2
eval_options=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds="$2"; shift 2 ;;
    --sequences) sequences="$2"; shift 2 ;;
    --textures) data="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --bin) bin="$2"; shift 2 ;;
    --static) static=1; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    --eval-options) eval_options="$2"; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"

one_seed() {
  local s="$1"
  "$bin" intruders --seed "$s" --sequences "$sequences" --data "$data" --out "$out/set_$s" > /dev/null
  "$bin" motion-eval $eval_options --recording "$out/set_$s" --out "$out/eval_$s" > "$out/eval_$s.log"
  if [ "$static" = 1 ]; then
    "$bin" intruders --seed "$s" --sequences 6 --static --data "$data" --out "$out/static_$s" > /dev/null
    "$bin" motion-eval $eval_options --recording "$out/static_$s" --out "$out/static_eval_$s" > "$out/static_eval_$s.log"
  fi
}

running=0
for s in $seeds; do
  one_seed "$s" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

field() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" <<< " $1"; }
printf '%-8s %8s %8s %8s %8s %8s\n' seed recall prec mota contin static
rows=""
for s in $seeds; do
  line="$(grep '^all:' "$out/eval_$s.log" | sed 's/^all: //')"
  st="-"
  if [ "$static" = 1 ]; then st="$(field "$(grep '^all:' "$out/static_eval_$s.log")" track_ids)"; fi
  r="$(field "$line" recall_ge12px)"; p="$(field "$line" precision_ge12px)"; m="$(field "$line" mota)"
  c="$(field "$line" continuity)"
  printf '%-8s %8s %8s %8s %8s %8s\n' "$s" "$r" "$p" "$m" "$c" "$st"
  rows+="$r $p $m $c"$'\n'
done
awk 'NF == 4 { n++; for (i = 1; i <= 4; i++) { s[i] += $i; if (n == 1 || $i < w[i]) w[i] = $i } }
     END { printf "%-8s %8.3f %8.3f %8.3f %8.3f\n%-8s %8.3f %8.3f %8.3f %8.3f\n", "mean", s[1]/n, s[2]/n, s[3]/n, s[4]/n,
           "worst", w[1], w[2], w[3], w[4] }' <<< "$rows"

vtest="$here/../shared/data/moving/vtest_a"
if [ -f "$vtest/truth.csv" ]; then
  "$bin" motion-eval $eval_options --recording "$vtest" --out "$out/vtest_a" > /dev/null 2>&1 || true
  if [ -f "$here/../shared/tools/score_tracks.py" ]; then
    echo "vtest_a (score_tracks.py, lenient): $(python3 "$here/../shared/tools/score_tracks.py" "$vtest/truth.csv" "$out/vtest_a/tracks.csv" | tail -1)"
  fi
fi
