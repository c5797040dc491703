#!/bin/sh
# How much faster `humsynth batch` is with two jobs than with one (issue 6 asks for >= 1.6x on two
# cores). Each capture runs in its own process, so the ideal is the number of cores; what is
# lost is the parent's waiting, uneven capture lengths at the end of the list, and whatever else
# the machine is doing (the best of REPEATS runs of each setting is kept, as timings on a shared
# machine only ever err upwards).
#
#   bench/batch_speedup.sh [HUMSYNTH] [CAPTURE...]
#
# HUMSYNTH defaults to build/release/app/humsynth; without captures it generates 8 performers
# (walk, 1,200 frames at 120 Hz, 1 mm noise, seeds 1-8) into a scratch folder. REPEATS (default 2)
# and JOBS (default 2) come from the environment.
set -eu
humsynth="${1:-build/release/app/humsynth}"
[ $# -gt 0 ] && shift
repeats="${REPEATS:-2}"
jobs="${JOBS:-2}"
scratch="$(mktemp -d "${TMPDIR:-/tmp}/humsynth_batch_speedup.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
if [ $# -eq 0 ]; then
  for seed in 1 2 3 4 5 6 7 8; do
    "$humsynth" generate --motion walk --frames 1200 --noise 1 --seed "$seed" \
      -o "$scratch/in/p$seed" > /dev/null
    set -- "$@" "$scratch/in/p$seed/capture.c3d"
  done
fi
best() {  # best JOBS CAPTURES...: the shortest wall time of $repeats fresh batches, seconds
  n="$1"; shift
  best_s=""
  r=0
  while [ $r -lt "$repeats" ]; do
    rm -rf "$scratch/out"
    start=$(date +%s.%N)
    "$humsynth" batch "$@" --jobs "$n" --quiet -o "$scratch/out" > /dev/null 2>&1 || true
    end=$(date +%s.%N)
    s=$(awk "BEGIN{print $end - $start}")
    best_s=$(awk "BEGIN{b=\"$best_s\"; print (b == \"\" || $s < b) ? $s : b}")
    r=$((r + 1))
  done
  echo "$best_s"
}
one=$(best 1 "$@")
many=$(best "$jobs" "$@")
echo "captures: $#, cores: $(nproc), best of $repeats"
echo "jobs=1: $one s"
echo "jobs=$jobs: $many s"
awk "BEGIN{printf \"speedup: %.2fx\\n\", $one / $many}"
