#!/usr/bin/env bash
# naplab --input against napfld on the same 7-column record (issue 11 item
# 6: naplab read its input in quadratic time and held it whole; the target
# is within 2x of napfld's time and memory flat in length). Both run side by
# side through farm-bench (pairs A B A B ..., the ratio taken pair by pair),
# at 1e5 and 1e6 samples, output to /dev/null.
#
#   scripts/bench-naplab-input.sh [RUNS]     (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
cargo build --release --quiet --bin creatmat --bin napfld --bin naplab
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
target/release/creatmat testdata/erterm/ERTERM004.DAT -o "$work/c.coef"
for n in 100000 1000000; do
  awk -v n="$n" 'BEGIN { dt = 1e-5; pi = 3.141592653589793
    for (i = 0; i < n; i++) { t = i * dt; s = sin(2 * pi * 7 * t)
      printf "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, 300 * s, 200 * cos(3 * t), -100 * s * s,
        2000 * sin(5 * t), 1500 * s, -1000 * cos(11 * t) } }' > "$work/in$n.txt"
  last=$(tail -n 1 "$work/in$n.txt" | cut -d' ' -f1)
  echo "== $n samples: A = naplab --input, B = napfld --input (same file, -o /dev/null)"
  farm-bench -n "$runs" --timeout 1200 \
    --vs "target/release/napfld --coef $work/c.coef --input $work/in$n.txt -o /dev/null" \
    -- target/release/naplab --errors testdata/erterm/ERTERM004.DAT --input "$work/in$n.txt" \
    --start 0 --dt 1e-5 --end "$last" -o /dev/null
done
