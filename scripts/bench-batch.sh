#!/usr/bin/env bash
# naprun at scale (docs/PERFORMANCE.md): time and peak memory of batches of
# synthetic tests of SAMPLES samples, by the number of tests and of jobs.
#
#   scripts/bench-batch.sh [SAMPLES] [COUNTS...]     # 100000 50 100 200
#
# The batch is written to a scratch directory by examples/bench_series.rs
# (not shipped): one ISO-MME test of SAMPLES samples at 10 kHz (the example
# series' T01 through the shipped package, with its noise), and as many
# descriptions as the largest count, each reading that test (zero offset,
# CFC 1000 on the nine channels, the zeroed correction, CFC 60 on the
# angular velocity, the summary row) and writing no trace, so that the disk
# holds one input rather than COUNT of them (B0020 on); each test still reads and
# parses its nine channels itself. A last run of 20 tests (B0000..B0019)
# writes every test's csv trace too. Prints a Markdown table: tests, jobs, wall time,
# tests/s, samples/s and peak RSS (GNU time's %M).
set -euo pipefail
cd "$(dirname "$0")/.."
samples=${1:-100000}
shift || true
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(50 100 200)
max=0
for c in "${counts[@]}"; do [ "$c" -gt "$max" ] && max=$c; done
cargo build --release --quiet --bin naprun --example bench_series
bin=$PWD/target/release
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/examples/bench_series" "$work/batch" $((max + 20)) "$samples" 20 testdata/nap9/package.dat 2>/dev/null
cd "$work/batch"
echo "| tests | jobs | csv traces | wall (s) | tests/s | samples/s | peak RSS (MB) |"
echo "|---:|---:|---|---:|---:|---:|---:|"
run() { # COUNT JOBS FIRST
  local n=$1 j=$2 first=$3 files=()
  for ((i = first; i < first + n; i++)); do files+=("$(printf 'B%04d.toml' "$i")"); done
  /usr/bin/time -f '%e %M' -o "$work/time" "$bin/naprun" -q -j "$j" "${files[@]}" --summary "$work/s.csv"
  read -r wall rss < "$work/time"
  local traces=no
  [ "$first" -eq 0 ] && traces=yes
  awk -v n="$n" -v j="$j" -v w="$wall" -v r="$rss" -v s="$samples" -v t="$traces" \
    'BEGIN { printf "| %d | %d | %s | %.2f | %.1f | %.3g | %.0f |\n", n, j, t, w, n / w, n * s / w, r / 1024 }'
}
# B0000..B0019 write their trace, B0020.. do not.
for c in "${counts[@]}"; do
  for j in 1 2; do run "$c" "$j" 20; done
done
for j in 1 2; do run 20 "$j" 0; done
