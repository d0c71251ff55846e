#!/usr/bin/env bash
# napfld measured side by side, in one run, against the floor of its own
# text work and against a base build (docs/PERFORMANCE.md):
#
#   * CPU (user + sys) of napfld over CPU of the floor program
#     (crates/nap-io/examples/csv_floor.rs: parse every number of the
#     16-column csv trace and write it back with ryu, one thread), and over
#     the same floor formatting with zmij, as napfld does (`csv_floor zmij`);
#   * wall time of napfld over wall time of BASE's napfld (default: main);
#   * with KERNEL=1, the correction kernel's throughput (criterion).
#
#   scripts/bench-napfld.sh [BASE]
#
# Environment: SAMPLES (default 1000000), ROUNDS (default 7; the medians are
# reported), BASE_BIN (a napfld built from BASE already: nothing is built
# for BASE then), KERNEL=1. The input is naplab's trace
# of a package with every kind of error under three angular and three
# linear sines at 100 kHz, every column a full-precision number. The output
# goes to /dev/null; BASE's and the working tree's outputs are first
# compared byte for byte (the script stops if they differ). Each round runs
# the three programs in turn, in a rotating order, so that a neighbour's
# load falls on all three alike.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-main}
n=${SAMPLES:-1000000}
rounds=${ROUNDS:-7}
work=$(mktemp -d)
cleanup() {
  git worktree remove --force "$work/base" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

echo "building the working tree and $base (release)" >&2
cargo build --release --quiet --bin naplab --bin creatmat --bin napfld
cargo build --release --quiet -p nap-io --example csv_floor
if [ -n "${BASE_BIN:-}" ]; then
  old=$BASE_BIN
else
  git worktree add --detach --quiet "$work/base" "$base"
  cargo build --release --quiet --bin napfld --manifest-path "$work/base/Cargo.toml" \
    --target-dir "$work/base-target"
  old=$work/base-target/release/napfld
fi
new=target/release/napfld
floor=target/release/examples/csv_floor

echo "writing the record ($n samples)" >&2
dt=0.00001
end=$(awk -v n="$n" -v dt="$dt" 'BEGIN { printf "%.5f", (n - 1) * dt }')
target/release/naplab --errors testdata/erterm/ERTERM009.DAT \
  --wdot-x sine:2000,7 --wdot-y sine:1500,5,0.3 --wdot-z sine:1000,11,1 \
  --acc-x sine:30,9 --acc-y sine:20,13,0.5 --acc-z sine:10,3,1 \
  --dt "$dt" --start 0 --end "$end" -o "$work/in.csv"
target/release/creatmat testdata/erterm/ERTERM009.DAT -o "$work/c.coef"
"$old" --coef "$work/c.coef" --input "$work/in.csv" -o "$work/old.csv"
"$new" --coef "$work/c.coef" --input "$work/in.csv" -o "$work/new.csv"
if ! cmp -s "$work/old.csv" "$work/new.csv"; then
  echo "the outputs differ:" >&2
  cmp "$work/old.csv" "$work/new.csv" >&2 || true
  exit 1
fi
rm -f "$work/old.csv" "$work/new.csv"

# One timed run: appends "wall cpu" to the program's file.
timed() {
  local tag=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$work/t" "$@" > /dev/null
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' "$work/t" >> "$work/times-$tag"
}
run() {
  case $1 in
    napfld) timed napfld "$new" --coef "$work/c.coef" --input "$work/in.csv" ;;
    base) timed base "$old" --coef "$work/c.coef" --input "$work/in.csv" ;;
    floor) timed floor "$floor" < "$work/in.csv" ;;
    zfloor) timed zfloor "$floor" zmij < "$work/in.csv" ;;
  esac
}
echo "timing $rounds rounds" >&2
order=(napfld base floor zfloor)
for ((r = 0; r < rounds; r++)); do
  for ((k = 0; k < 4; k++)); do run "${order[$(((r + k) % 4))]}"; done
done

median() { # column of file
  sort -g -k"$2" "$work/times-$1" | awk -v c="$2" '{ v[NR] = $c } END {
    printf "%.3f", NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
nw=$(median napfld 1) nc=$(median napfld 2)
bw=$(median base 1) bc=$(median base 2)
fw=$(median floor 1) fc=$(median floor 2)
zw=$(median zfloor 1) zc=$(median zfloor 2)
printf '%-22s %9s %9s\n' "median of $rounds runs" "wall (s)" "CPU (s)"
printf '%-22s %9s %9s\n' "napfld (this tree)" "$nw" "$nc" "napfld ($base)" "$bw" "$bc" \
  "floor (csv_floor)" "$fw" "$fc" "floor, zmij" "$zw" "$zc"
awk -v nc="$nc" -v fc="$fc" -v zc="$zc" -v nw="$nw" -v bw="$bw" -v bc="$bc" -v b="$base" 'BEGIN {
  printf "napfld CPU / floor CPU      %.2fx   (target <= 1.0x)\n", nc / fc
  printf "napfld CPU / zmij floor CPU %.2fx\n", nc / zc
  printf "napfld wall / %s wall   %.2fx   (target <= 0.6x)\n", b, nw / bw
  printf "napfld CPU / base CPU       %.2fx\n", nc / bc }'
echo "input $(du -h "$work/in.csv" | cut -f1), $n samples, output identical to $base's;" \
  "$(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "${KERNEL:-0}" = 1 ]; then
  cargo bench --quiet -p nap-core --bench kernel -- 'field/rk4-cubic' 2>/dev/null |
    grep -E 'rk4-cubic|thrpt' || true
fi
