#!/bin/sh
# Peak memory (max RSS, /usr/bin/time) of nap9, expfile and uds2ascii against
# the length of their channels (docs/PERFORMANCE.md): nap9 and expfile stream
# their channels, so their peak must stay flat in the length (<= 64 MB at
# 1e7 samples); uds2ascii holds one file, no more than its header announces;
# a stream that is not a UDS file is refused at its first record.
#
#   scripts/bench-memory.sh                 # 1e6 and 1e7 samples
#   SIZES="100000 1000000" scripts/bench-memory.sh
#   NAP_BIN=target/release scripts/bench-memory.sh
#
# The channels are generated in a temporary directory (removed at the end):
# one ASCII file (one value a line), one UDS-1992 IEEE file and one ISO-MME
# channel file of N samples each, each given to all nine (six) channel flags.
# Output goes to /dev/null. Figures are in docs/PERFORMANCE.md.
set -eu
BIN=${NAP_BIN:-target/debug}
SIZES=${SIZES:-"1000000 10000000"}
for t in nap9 expfile uds2ascii; do
    [ -x "$BIN/$t" ] || { echo "no $BIN/$t: cargo build --bins first" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# gen N: writes $work/N.txt (ASCII), $work/N.uds (UDS-1992, IEEE) and
# $work/T/Channel/T.001 (ISO-MME) of a 50 Hz sine in g, every 1e-4 s.
gen() {
    python3 - "$work" "$1" <<'EOF'
import math, os, struct, sys
work, n = sys.argv[1], int(sys.argv[2])
vals = [round(50 * math.sin(2 * math.pi * 50 * k * 1e-4), 3) for k in range(n)]
with open(f"{work}/{n}.txt", "w") as f:
    f.write("\n".join(repr(v) for v in vals))
    f.write("\n")
def text(rec, off, width, s):
    rec[off:off + width] = s.ljust(width).encode("latin-1")
head = bytearray(b" " * 512)
text(head, 0, 12, "UDS-1992")
head[12:16] = struct.pack("<i", 1)
text(head, 16, 10, "Y")
text(head, 26, 5, "IEEE")
curve = bytearray(b" " * 512)
text(curve, 0, 12, "CURVE HDR")
curve[12:16] = struct.pack("<i", 1)
text(curve, 16, 10, "Y")
text(curve, 108, 20, "G'S")
text(curve, 148, 20, "SECONDS")
curve[278:282] = struct.pack("<i", 0)
curve[282:286] = struct.pack("<i", n - 1)
curve[286:290] = struct.pack("<f", 1e-4)
curve[310:314] = struct.pack("<f", 1.0)
with open(f"{work}/{n}.uds", "wb") as f:
    f.write(head)
    f.write(curve)
    for r in range(0, n, 125):
        rec = bytearray(b" " * 512)
        text(rec, 0, 12, "Y DATA")
        chunk = vals[r:r + 125]
        rec[12:12 + 4 * len(chunk)] = struct.pack(f"<{len(chunk)}f", *chunk)
        f.write(rec)
d = f"{work}/T{n}/Channel"
os.makedirs(d, exist_ok=True)
with open(f"{work}/T{n}/T.mme", "w") as f:
    f.write("Data format edition number  :1.6\n")
with open(f"{d}/T.chn", "w") as f:
    f.write("Number of channels          :1\n")
    f.write("Name of channel 001         :11HEADCG00H3ACX0 / a0x\n")
with open(f"{d}/T.001", "w") as f:
    f.write("Channel code                :11HEADCG00H3ACX0\n"
            "Unit                        :g\n"
            "Time of first sample        :0\n"
            "Sampling interval           :0.0001\n"
            f"Number of samples           :{n}\n")
    f.write("\n".join(repr(v) for v in vals))
    f.write("\n")
EOF
}

# peak LABEL CMD...: runs CMD (stdout to /dev/null), prints its peak RSS and
# time, and its first line of stderr when it fails.
peak() {
    label=$1
    shift
    if /usr/bin/time -f "%M %e" -o "$work/time" "$@" >/dev/null 2>"$work/err"; then
        status=ok
    else
        status="exit $?: $(head -c 100 "$work/err" | head -1)"
    fi
    # A failing command's time file opens with "Command exited ...".
    read -r kb secs <<EOT || true
$(tail -1 "$work/time")
EOT
    printf '%-44s %8.1f MB %7s s  %s\n' "$label" "$(echo "$kb / 1024" | bc -l)" "$secs" "$status"
}

nine() {
    f=$1
    shift
    echo --a0x "$f" --a0y "$f" --a0z "$f" --a1y "$f" --a1z "$f" --a2x "$f" --a2z "$f" --a3x "$f" --a3y "$f"
}

printf '%-44s %11s %9s\n' "run" "peak RSS" "time"
for n in $SIZES; do
    gen "$n"
    a="$work/$n.txt"
    u="$work/$n.uds"
    i="$work/T$n/Channel/T.001"
    # shellcheck disable=SC2046
    peak "nap9, 9 x ASCII, $n samples" "$BIN/nap9" $(nine "$a") --arms 1.5 --dt 0.0001
    # shellcheck disable=SC2046
    peak "nap9, 9 x UDS, $n samples" "$BIN/nap9" $(nine "$u") --arms 1.5
    # shellcheck disable=SC2046
    peak "nap9, 9 x ISO-MME, $n samples" "$BIN/nap9" $(nine "$i") --arms 1.5
    # shellcheck disable=SC2046
    peak "nap9, 9 x ISO-MME by code, --zero, $n" "$BIN/nap9" \
        $(nine "$work/T$n/T.mme:11HEADCG00H3ACX0") --arms 1.5 --zero 0,0.01
    peak "expfile, 6 x UDS, $n samples" "$BIN/expfile" --qdotx "$u" --qdoty "$u" --qdotz "$u" \
        --gdotx "$u" --gdoty "$u" --gdotz "$u" --ignore-yunits
    peak "uds2ascii (holds the file), $n samples" "$BIN/uds2ascii" "$u"
    rm -rf "$work/$n.txt" "$work/$n.uds" "$work/T$n"
done
peak "uds2ascii /dev/zero (refused)" "$BIN/uds2ascii" /dev/zero
peak "uds2ascii - < /dev/urandom (refused)" sh -c "'$BIN/uds2ascii' - < /dev/urandom"
peak "nap9 --a0x /dev/zero (refused)" "$BIN/nap9" $(nine /dev/zero) --arms 1.5 --dt 0.0001
