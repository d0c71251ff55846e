#!/usr/bin/env bash
# Draws the report's verification figures from our runs (docs/VERIFICATION.md)
# with napplot, each with the value the report publishes marked on it:
#
#   fig66-test20-uncorrected.svg  Figure 66 (Test 20, ERTERM012, before
#                                 correction), over Figure 63's true input
#   fig67-test20-corrected.svg    Figure 67 (Test 20 after correction)
#   fig67-test20-peak.svg         Figure 67's peak, close up: the report's
#                                 9,989 against each integrator's peak
#   fig76-tests20-24-uncorrected.svg  the five uncorrected runs behind
#                                 Figure 76 (Figures 66, 68, 70, 72, 74)
#   test6-apparent.svg            Test 6's apparent linear acceleration
#                                 (Figure 8: "> 2000 g")
#   test6-residual.svg            Test 6's residual after correction by the
#                                 three integrators, log scale (Figure 38;
#                                 Section 6.1.1: "29 g to 35 g" for Tests
#                                 2, 4, 6)
#
#   scripts/report-figures.sh [OUT_DIR [RUNS_DIR]]
#
# OUT_DIR defaults to docs/figures. RUNS_DIR holds naplab's traces of the
# verification as scripts/verify-report.sh names them (test6.csv,
# test20.csv ... test24.csv), which it passes; without it the runs are made
# here with the same arguments. Every figure is drawn twice and the two
# compared byte for byte: the same runs must give the same pictures.
# Builds the release binaries first (NAP_BIN=DIR uses the tools in DIR
# instead); needs only cargo, bash and coreutils.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/figures}
runs=${2:-}
bin=${NAP_BIN:-}
if [ -z "$bin" ]; then
  cargo build --release --quiet --bins
  bin=${CARGO_TARGET_DIR:-target}/release
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
E=testdata/erterm
mkdir -p "$out"

# lab NUM MATRIX ARGS...: naplab's trace of test NUM, from RUNS_DIR when
# given, else run here; its path on stdout.
lab() {
  local num="$1" m="$2" f
  shift 2
  f="$work/test$num.csv"
  if [ -n "$runs" ]; then
    cp "$runs/test$num.csv" "$f"
  else
    "$bin/naplab" --errors "$E/$m.DAT" "$@" -o "$f"
  fi
  echo "$f"
}
# fld LAB MATRIX METHOD: napfld's correction of LAB; its path on stdout.
fld() {
  local f="${1%.csv}-$3.csv"
  "$bin/creatmat" "$E/$2.DAT" -o "$work/$2.coef"
  "$bin/napfld" --coef "$work/$2.coef" --input "$1" --method "$3" -o "$f"
  echo "$f"
}

cross=(--wdot-y halfsine:10000,0.1 --acc-x halfsine:50,0.1)
all3=(--wdot-x halfsine:20000,0.1 --wdot-y halfsine:20000,0.1 --wdot-z halfsine:20000,0.1)
t6=$(lab 6 ERTERM009 "${all3[@]}")
t6e=$(fld "$t6" ERTERM009 euler)
t6f=$(fld "$t6" ERTERM009 rk4-frozen)
t6r=$(fld "$t6" ERTERM009 rk4)
t20=$(lab 20 ERTERM012 "${cross[@]}")
t20e=$(fld "$t20" ERTERM012 euler)
t20f=$(fld "$t20" ERTERM012 rk4-frozen)
t20r=$(fld "$t20" ERTERM012 rk4)
t21=$(lab 21 ERTERM013 "${cross[@]}")
t22=$(lab 22 ERTERM014 "${cross[@]}")
t23=$(lab 23 ERTERM015 "${cross[@]}")
t24=$(lab 24 ERTERM016 "${cross[@]}")

# figures DIR: every figure into DIR.
figures() {
  local d="$1"
  "$bin/napplot" --param wdoty --param gdoty "$t20" --wide-first \
    --title "Figure 66: Test 20 (ERTERM012, 5 % cross-axis), angular acceleration before correction" \
    --label "true input WDOTY (Figure 63)" --label "estimated GDOTY, uncorrected (Figure 66)" \
    --mark "0.0715,14688,report: 14,688 rad/s² at 0.0715 s" -o "$d/fig66-test20-uncorrected.svg"
  "$bin/napplot" --param wdoty "$t20" "$t20r" "$t20f" --wide-first \
    --title "Figure 67: Test 20 (ERTERM012, 5 % cross-axis), angular acceleration after correction" \
    --label "true input WDOTY" --label "corrected, RK4" --label "corrected, NAPFLDRK as listed" \
    --level "9989,report: corrected peak 9,989 rad/s²" -o "$d/fig67-test20-corrected.svg"
  "$bin/napplot" --param wdoty "$t20" "$t20r" "$t20e" "$t20f" --wide-first \
    --title "Figure 67, the peak: Test 20 after correction by each integrator, 1,000 samples/s" \
    --label "true input WDOTY" --label "RK4" --label "NAPFLDEUL (euler)" \
    --label "NAPFLDRK as listed (rk4-frozen)" --x-range 0.042,0.058 --y-range 9900,10080 \
    --level "9989,report: corrected peak 9,989 rad/s²" -o "$d/fig67-test20-peak.svg"
  "$bin/napplot" --param gdoty "$t20" "$t21" "$t22" "$t23" "$t24" \
    --title "Figure 76's runs: Tests 20-24, angular acceleration GDOTY before correction" \
    --label "Test 20, 5 % (ERTERM012)" \
    --label "Test 21, 4 % (ERTERM013)" --label "Test 22, 3 % (ERTERM014)" \
    --label "Test 23, 2 % (ERTERM015)" --label "Test 24, 1 % (ERTERM016)" \
    --mark "0.0715,14688,report: 14,688" --mark "0.0672,13393,13,393" \
    --mark "0.0625,12282,12,282" --mark "0.0578,11362,11,362" --mark "0.0535,10613,10,613" \
    -o "$d/fig76-tests20-24-uncorrected.svg"
  "$bin/napplot" --param qdotx --param qdoty --param qdotz "$t6" --wide-first \
    --title "Test 6 (ERTERM009, 20,000 rad/s² about x, y, z): apparent linear acceleration before correction" \
    --label "QDOTX" --label "QDOTY" --label "QDOTZ" \
    --level "2000,report (Section 5.3, Figure 8): > 2,000 g" -o "$d/test6-apparent.svg"
  "$bin/napplot" --param rz --reference "$t6" "$t6e" "$t6f" "$t6r" --log --wide-first --y-range 1e-11,1000 \
    --title "Test 6: residual |corrected - true| of RZ after correction, 1,000 samples/s" \
    --label "NAPFLDEUL (euler)" --label "NAPFLDRK as listed (rk4-frozen)" --label "RK4" \
    --level "29..35,report (Section 6.1.1): 29 g to 35 g" -o "$d/test6-residual.svg"
}

figures "$out"
mkdir "$work/again"
figures "$work/again"
for f in "$work"/again/*.svg; do
  if ! cmp -s "$f" "$out/$(basename "$f")"; then
    echo "report-figures: $(basename "$f") differs between two drawings of the same runs" >&2
    exit 1
  fi
done
echo "report-figures: $(ls "$work"/again/*.svg | wc -l) figures in $out, each drawn twice, identical" >&2
