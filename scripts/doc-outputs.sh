#!/usr/bin/env bash
# Regenerates every tool output the docs quote (README.md, docs/*.md): each
# block between `<!-- BEGIN output[: COMMAND] -->` and `<!-- END output -->`,
# by rerunning its command as tests/doc_outputs.rs describes (per file, in
# order, in a scratch directory, the built tools on PATH, NAP the repository
# root). Without NAP_BLESS the same test fails when a quoted output is stale,
# so `cargo test --workspace` keeps the docs honest; this script is how to
# bring them up to date after a change that alters what a tool prints.
#
#   scripts/doc-outputs.sh
#
# Then review the change (git diff -- README.md docs) before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
NAP_BLESS=1 cargo test --quiet -p nap --test tests -- doc_outputs::quoted_outputs_are_what_the_commands_print
