#!/bin/sh
# How much faster `humsynth batch` is with two jobs than with one (the target is >= 1.6x on two
# cores). Each capture runs in its own process, so the ideal is the number of cores; what is
# lost is the parent's waiting, uneven capture lengths at the end of the list, and whatever else
# the machine is doing (the best of REPEATS runs of each setting is kept, as timings on a shared
# machine only ever err upwards; the two settings alternate).
#
#   bench/batch_speedup.sh [HUMSYNTH] [CAPTURE...]
#
# On a shared machine the cores may not be free, so the script also measures the machine's own
# ceiling right before and after: the speedup of JOBS copies of a pure CPU loop (awk) over one,
# the most any batch could get at that moment, and prints the batch's speedup against it.
#
# HUMSYNTH defaults to build/release/app/humsynth; without captures it generates 8 performers
# (walk, 1,200 frames at 120 Hz, 1 mm noise, seeds 1-8) into a scratch folder. REPEATS (default 3)
# and JOBS (default 2) come from the environment.
set -eu
humsynth="${1:-build/release/app/humsynth}"
[ $# -gt 0 ] && shift
repeats="${REPEATS:-3}"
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
# The sum of the captures' own wall times (summary.csv's seconds): with N jobs on N free cores it
# stays what it is with one job; when it grows by the factor the speedup lacks, the cores were not
# free (another process had them), not the batch serial.
run_seconds() {
  awk -F, 'NR > 1 && $10 != "" {s += $10} END {printf "%.2f", s}' "$scratch/out/summary.csv"
}
batch() {  # batch JOBS CAPTURES...: one fresh batch, prints its wall time in seconds
  n="$1"; shift
  rm -rf "$scratch/out"
  start=$(date +%s.%N)
  "$humsynth" batch "$@" --jobs "$n" --quiet -o "$scratch/out" > /dev/null 2>&1 || true
  end=$(date +%s.%N)
  s=$(awk "BEGIN{print $end - $start}")
  echo "  jobs=$n: $s s wall, captures' own times sum to $(run_seconds) s" >&2
  echo "$s"
}
now() { date +%s.%N; }
ceiling() {  # the speedup of $jobs concurrent CPU loops over one (ideal: $jobs)
  loop="BEGIN{for(i=0;i<2e7;i++)s+=i}"
  a=$(now); awk "$loop"; b=$(now)
  k=0; while [ $k -lt "$jobs" ]; do awk "$loop" & k=$((k + 1)); done; wait
  c=$(now)
  awk "BEGIN{printf \"%.2f\", $jobs * ($b - $a) / ($c - $b)}"
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
ceiling_before=$(ceiling)
# Alternating, so both settings see the machine alike; the best of each is kept.
one=""
many=""
r=0
while [ $r -lt "$repeats" ]; do
  t=$(batch 1 "$@")
  if [ -z "$one" ] || awk "BEGIN{exit !($t < $one)}"; then one="$t"; fi
  t=$(batch "$jobs" "$@")
  if [ -z "$many" ] || awk "BEGIN{exit !($t < $many)}"; then many="$t"; fi
  r=$((r + 1))
done
ceiling_after=$(ceiling)
echo "captures: $#, cores: $(nproc), best of $repeats"
echo "jobs=1: $one s"
echo "jobs=$jobs: $many s"
awk "BEGIN{printf \"speedup: %.2fx\\n\", $one / $many}"
echo "the machine's ceiling (jobs=$jobs CPU loops over one): ${ceiling_before}x before, ${ceiling_after}x after"
awk "BEGIN{printf \"speedup against the ceiling: %.2f\\n\", 2 * ($one / $many) / ($ceiling_before + $ceiling_after)}"
