#!/usr/bin/env bash
# Bands on a long record through the binaries (the speed target of
# docs/PERFORMANCE.md: 1,000 coefficient draws on a 1e5-sample record in
# <= 30 s):
# naplab writes a 100,000-sample record (Test 7's package, half-sines of
# 2,000 / -1,500 rad/s^2 and 30 g over 0.1 s at 1e6 samples/s), naptol a
# calibration-sized covariance, then `napfld --covariance --draws N` is
# timed three times (wall and peak RSS). Figures go in docs/PERFORMANCE.md.
#
#   scripts/bench-bands.sh [DRAWS]     (default 1,000)
#   NAP_BIN=DIR scripts/bench-bands.sh  (binaries already built in DIR)
set -euo pipefail
cd "$(dirname "$0")/.."
draws=${1:-1000}
bin=${NAP_BIN:-target/release}
if [ -z "${NAP_BIN:-}" ]; then
  cargo build --release --quiet --bin creatmat --bin napfld --bin naplab --bin naptol
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/naplab" --errors testdata/erterm/ERTERM007.DAT --wdot-x halfsine:2000,0.1 \
  --wdot-y halfsine:-1500,0.1 --acc-x halfsine:30,0.1 --dt 1e-6 --end 0.099999 -o "$work/lab.csv"
n=$(($(wc -l < "$work/lab.csv") - 1))
"$bin/creatmat" testdata/erterm/ERTERM007.DAT -o "$work/c.coef"
"$bin/naptol" --bias 0.1 --scale 1% --cross 1% --location 0.002 --arms 1.5 -o "$work/tol.cov"
echo "napfld --coef c.coef --input lab.csv --covariance tol.cov --draws $draws ($n samples, $(nproc) cores)"
for run in 1 2 3; do
  rm -f "$work/out.csv"
  /usr/bin/time -f "%e %M" -o "$work/time" "$bin/napfld" --coef "$work/c.coef" \
    --input "$work/lab.csv" --covariance "$work/tol.cov" --draws "$draws" -o "$work/out.csv"
  read -r secs kb < "$work/time"
  awk -v n="$n" -v d="$draws" -v s="$secs" -v kb="$kb" -v r="$run" \
    'BEGIN { printf "  run %d: %.2f s = %.2f M sample-corrections/s, peak RSS %.1f MB\n", r, s, n * d / s / 1e6, kb / 1024 }'
done
