#!/usr/bin/env bash
# End-to-end throughput and peak memory of napfld and naplab on one long
# 7-column record (parse, RK4 correction or laboratory model, CSV output),
# then of napinj on long corrected traces (read, criteria, summary).
# Figures go in docs/PERFORMANCE.md.
#
#   scripts/bench-e2e.sh [SAMPLES]     (default 1,000,000)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-1000000}
cargo build --release --quiet --bin creatmat --bin napfld --bin naplab --bin napinj
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A smooth record at 100,000 samples/s, every value at full precision.
awk -v n="$n" 'BEGIN { dt = 1e-5; pi = 3.141592653589793
  for (i = 0; i < n; i++) { t = i * dt; s = sin(2 * pi * 7 * t)
    printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, 300 * s, 200 * cos(3 * t), -100 * s * s,
      2000 * sin(5 * t), 1500 * s, -1000 * cos(11 * t) } }' > "$work/in.txt"
target/release/creatmat testdata/erterm/ERTERM004.DAT -o "$work/c.coef"
# naplab's grid is the error file's unless given: the record's own, to its
# last sample.
last=$(tail -n 1 "$work/in.txt" | cut -d' ' -f1)
tools=(
  "napfld --coef $work/c.coef --input $work/in.txt"
  "naplab --errors testdata/erterm/ERTERM004.DAT --input $work/in.txt --start 0 --dt 1e-5 --end $last"
)
for cmd in "${tools[@]}"; do
  tool=${cmd%% *}
  echo "$tool: ${cmd#* } -o out.csv"
  for run in 1 2 3; do
    # Start each run with the previous run's output gone and flushed, so
    # that its write-back is not timed against this one.
    rm -f "$work/out.csv"
    sync
    # shellcheck disable=SC2086 # the command's words split on purpose
    /usr/bin/time -f "%e %M" -o "$work/time" target/release/$cmd -o "$work/out.csv"
    read -r secs kb < "$work/time"
    awk -v n="$n" -v s="$secs" -v kb="$kb" -v r="$run" -v t="$tool" \
      'BEGIN { printf "  %s run %d: %d samples in %.2f s = %.2f M samples/s, peak RSS %.1f MB\n", t, r, n, s, n / s / 1e6, kb / 1024 }'
  done
done
echo "input $(du -h "$work/in.txt" | cut -f1), output $(du -h "$work/out.csv" | cut -f1), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
# napinj, end to end: the criteria of a 1,000,000-sample trace (the
# target: <= 0.5 s, docs/PERFORMANCE.md). Two records: napfld's output above (smooth, every
# window worth a look), and one head impact at 100 kHz over 10 s (naplab's
# trace of ERTERM009: 80 g for 10 ms, 6,000 rad/s^2 for 12 ms).
end=$(awk -v n="$n" 'BEGIN { printf "%.5f", (n - 1) * 1e-5 }')
target/release/naplab --errors testdata/erterm/ERTERM009.DAT --acc-x halfsine:80,0.01 \
  --wdot-y halfsine:6000,0.012 --dt 0.00001 --end "$end" -o "$work/impact.csv"
for rec in out impact; do
  for run in 1 2 3; do
    /usr/bin/time -f "%e %M %U %S" -o "$work/time" target/release/napinj "$work/$rec.csv" -o "$work/s.csv"
    read -r secs kb user sys < "$work/time"
    rows=$(($(wc -l < "$work/$rec.csv") - 1))
    awk -v n="$rows" -v s="$secs" -v kb="$kb" -v r="$run" -v rec="$rec" -v cpu="$user + $sys" \
      'BEGIN { printf "napinj %s.csv run %d: %d samples in %.2f s (cpu %s s), peak RSS %.1f MB\n", rec, r, n, s, cpu, kb / 1024 }'
  done
done
echo "$(du -h "$work/impact.csv" | cut -f1) impact trace, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
