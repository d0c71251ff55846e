#!/usr/bin/env bash
# Shows that a change of code leaves every output of the tools as it was:
# every tool invocation the CLI tests make is recorded once, then replayed
# with the tools of BASE (default: where HEAD left main) and with those of
# the working tree,
# and their exit codes, stdout, stderr and the files they leave are compared.
#
#   scripts/same-output.sh [BASE]
#   SAME_OUTPUT_TESTS="napfld hostile" scripts/same-output.sh [BASE]
#
# Prints one line per invocation that differs (its tool and arguments) and
# `same output: N of N invocations`; exits 1 if any differs. Tests that fail
# with BASE's tools (tests of new behaviour) are named, and their
# invocations compared like the others. Needs cargo,
# git, bash, tar and sha256sum. Builds BASE in a temporary worktree (a few
# minutes on two cores). A run whose output depends on thread timing would
# show up as a difference; replay twice to tell. An invocation fed more
# than 64 MiB on stdin (an endless stream) is run but not recorded.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
base=${1:-$(git merge-base HEAD main)}
work=$(mktemp -d)
tools="conv creatmat expfile nap9 napcal napcfc napfld napinj naplab napplot naprun naptol uds2ascii"
# The most of a tool's stdin that is recorded (see the wrapper below).
stdin_cap=$((64 << 20))
saved="$work/saved"
mkdir -p "$work/rec" "$saved"

restore() {
  # Put the working tree's tools back where the test binaries find them.
  for t in $tools; do
    [ -e "$saved/$t" ] && mv -f "$saved/$t" "target/debug/$t"
  done
  git worktree remove --force "$work/base" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap restore EXIT

echo "building $base and the working tree" >&2
git worktree add --detach --quiet "$work/base" "$base"
cargo build --quiet --bins --manifest-path "$work/base/Cargo.toml" --target-dir "$work/base-target"
cargo build --quiet --bins
mkdir -p "$work/bin-new"
for t in $tools; do cp -p "target/debug/$t" "$work/bin-new/$t"; done
tests=$(cargo test -p nap --no-run 2>&1 | sed -n 's/.*Executable tests\/.*(\(.*\))/\1/p')
[ -n "$tests" ] || { echo "no CLI test binaries found" >&2; exit 2; }
# The tests to run: all of them, or only those of these modules of the test
# binary (the files of tests/ without .rs, e.g. "napfld hostile"; a test's
# name starts with its module's): the recording keeps a copy of every
# invocation's directory, which for the whole suite takes tens of GB.
only=()
if [ -n "${SAME_OUTPUT_TESTS:-}" ]; then
  for n in $SAME_OUTPUT_TESTS; do
    mapfile -t -O "${#only[@]}" only < <(for b in $tests; do "$b" --list --format terse; done |
      sed -n "s/^\($n::[^ ]*\): test\$/\1/p")
  done
  [ "${#only[@]}" -gt 0 ] || { echo "no tests in the modules $SAME_OUTPUT_TESTS" >&2; exit 2; }
  only=(--exact "${only[@]}")
fi

# 1. Record: each tool is a wrapper that saves its invocation, then runs
#    BASE's tool.
for t in $tools; do
  mv "target/debug/$t" "$saved/$t"
  cat > "target/debug/$t" <<EOF
#!/usr/bin/env bash
d=\$(mktemp -d "$work/rec/XXXXXXXX")
echo $t > "\$d/tool"; printf '%s\0' "\$@" > "\$d/args"; pwd > "\$d/cwd"
case "\$PWD" in
  "$repo"*) echo repo > "\$d/kind" ;;
  *) echo tmp > "\$d/kind"; tar -C "\$PWD" -cf "\$d/cwd.tar" . 2>/dev/null || true ;;
esac
if [ -p /dev/stdin ] || [ -f /dev/stdin ]; then
  # At most stdin_cap bytes are kept: a test that pipes an endless stream
  # (cat head /dev/zero | uds2ascii -) is not replayed, and the tool gets
  # what was read and the rest of the stream, as without the recording.
  head -c $((stdin_cap + 1)) > "\$d/stdin"
  if [ "\$(stat -c %s "\$d/stdin")" -gt $stdin_cap ]; then
    { cat "\$d/stdin"; rm -rf "\$d"; exec cat; } | "$work/base-target/debug/$t" "\$@"
    exit "\${PIPESTATUS[1]}"
  fi
  exec "$work/base-target/debug/$t" "\$@" < "\$d/stdin"
fi
exec "$work/base-target/debug/$t" "\$@"
EOF
  chmod +x "target/debug/$t"
done
echo "recording the invocations of the CLI tests" >&2
# A test of behaviour the working tree adds fails against BASE's tools; its
# invocations are recorded all the same (the harness runs every test), and
# the replay below shows how they differ. The failing tests are named.
for b in $tests; do "$b" --quiet "${only[@]}" < /dev/null > "$work/test.log" 2>&1 || {
  echo "tests failing with $base's tools (recorded all the same): $b" >&2
  grep -E '^    [a-z0-9_:]+$' "$work/test.log" | sed 's/^    /  /' >&2 || true; }
done
for t in $tools; do mv -f "$saved/$t" "target/debug/$t"; done
compgen -G "$work/rec/*/tool" > /dev/null || { echo "nothing was recorded" >&2; exit 2; }

# 2. Replay with each set of tools: one line per invocation.
replay() {
  local bin=$1 out=$2
  : > "$out"
  for d in "$work"/rec/*/; do
    local tool cwd kind stdin code files
    tool=$(cat "$d/tool"); cwd=$(cat "$d/cwd"); kind=$(cat "$d/kind")
    mapfile -d '' args < "$d/args"
    if [ "$kind" = tmp ]; then rm -rf "$cwd"; mkdir -p "$cwd"; tar -xf "$d/cwd.tar" -C "$cwd"; fi
    stdin=/dev/null; [ -f "$d/stdin" ] && stdin="$d/stdin"
    code=0
    (cd "$cwd" && "$bin/$tool" "${args[@]}" < "$stdin" > "$work/o.out" 2> "$work/o.err") || code=$?
    files=-
    if [ "$kind" = tmp ]; then
      files=$(cd "$cwd" && { find . -mindepth 1 -type f -print0 | sort -z | xargs -0 -r sha256sum
              find . -mindepth 1 -type l -printf '%p -> %l\n' | sort; } | sha256sum | cut -c1-16)
      rm -rf "$cwd"
    fi
    echo "$(basename "$d") $tool $code $(sha256sum < "$work/o.out" | cut -c1-16)" \
         "$(sha256sum < "$work/o.err" | cut -c1-16) $files" >> "$out"
  done
}
echo "replaying with $base's tools and the working tree's" >&2
replay "$work/base-target/debug" "$work/base.txt"
replay "$work/bin-new" "$work/new.txt"

total=$(wc -l < "$work/base.txt")
differ=0
while read -r id tool _; do
  differ=$((differ + 1))
  echo "differs: $tool $(tr '\0' ' ' < "$work/rec/$id/args")"
done < <(diff "$work/base.txt" "$work/new.txt" | sed -n 's/^< //p')
echo "same output: $((total - differ)) of $total invocations"
[ "$differ" -eq 0 ]
