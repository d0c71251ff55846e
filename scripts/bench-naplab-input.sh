#!/usr/bin/env bash
# naplab --input against napfld on the same 7-column record
# (docs/PERFORMANCE.md: naplab once read its input in quadratic time and
# held it whole; the target is within 2x of napfld's time and memory flat in
# length). Both run side by
# side in pairs A B A B ... (A = naplab, B = napfld), each timed by
# /usr/bin/time, the ratios taken pair by pair (so a drift in the machine's
# speed falls on both), at 1e5 and 1e6 samples, output to /dev/null. Prints
# the medians of the pair ratios and of each program's peak memory.
#
#   scripts/bench-naplab-input.sh [PAIRS]     (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
pairs=${1:-5}
cargo build --release --quiet --bin creatmat --bin napfld --bin naplab
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
target/release/creatmat testdata/erterm/ERTERM004.DAT -o "$work/c.coef"
# One timed run: "wall cpu peak_KiB" on stdout.
timed() {
  /usr/bin/time -f "%e %U %S %M" -o "$work/t" "$@" > /dev/null
  awk '{ printf "%.3f %.3f %d\n", $1, $2 + $3, $4 }' "$work/t"
}
median() { sort -g | awk '{ v[NR] = $1 } END {
  printf "%.2f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
printf '%9s %22s %24s %14s %14s\n' samples "naplab/napfld cpu" "naplab/napfld wall" \
  "naplab peak" "napfld peak"
for n in 100000 1000000; do
  awk -v n="$n" 'BEGIN { dt = 1e-5; pi = 3.141592653589793
    for (i = 0; i < n; i++) { t = i * dt; s = sin(2 * pi * 7 * t)
      printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, 300 * s, 200 * cos(3 * t), -100 * s * s,
        2000 * sin(5 * t), 1500 * s, -1000 * cos(11 * t) } }' > "$work/in$n.txt"
  last=$(tail -n 1 "$work/in$n.txt" | cut -d' ' -f1)
  : > "$work/pairs"
  # One pair not counted first (caches), then the pairs.
  for ((k = 0; k <= pairs; k++)); do
    a=$(timed target/release/naplab --errors testdata/erterm/ERTERM004.DAT \
      --input "$work/in$n.txt" --start 0 --dt 1e-5 --end "$last" -o /dev/null)
    b=$(timed target/release/napfld --coef "$work/c.coef" --input "$work/in$n.txt" -o /dev/null)
    [ "$k" -gt 0 ] && echo "$a $b" >> "$work/pairs"
  done
  cpu=$(awk '{ print $2 / $5 }' "$work/pairs" | median)
  wall=$(awk '{ print $1 / $4 }' "$work/pairs" | median)
  pa=$(awk '{ print $3 / 1024 }' "$work/pairs" | median)
  pb=$(awk '{ print $6 / 1024 }' "$work/pairs" | median)
  printf '%9s %22s %24s %10s MiB %10s MiB\n' "$n" "$cpu" "$wall" "$pa" "$pb"
done
echo "medians of $pairs pairs; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
