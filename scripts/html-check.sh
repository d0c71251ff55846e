#!/usr/bin/env bash
# Opens nap-plot's index.html in a real browser: headless
# Chromium from Debian's packages loads a series page, takes a screenshot and
# dumps the DOM; the test (crates/nap-plot/tests/browser.rs) checks that the
# screenshot is not blank, that the page logged nothing and raised no script
# error, and that the table sorts.
#
#   scripts/html-check.sh
#
# Installs Chromium first if it is missing (apt-get, as root or with sudo;
# about 90 s with the download on this project's machines). The page and the
# screenshot are kept in target/html-check/ to look at.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  start=$(date +%s)
  echo "html-check: installing chromium from Debian's packages" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  echo "html-check: chromium installed in $(( $(date +%s) - start )) s" >&2
fi
mkdir -p target/html-check
NAP_CHROMIUM="$(command -v chromium)" NAP_HTML_CHECK_DIR="$PWD/target/html-check" \
  cargo test -p nap-plot --test browser -- --ignored
echo "html-check: screenshot in target/html-check/screenshot.png" >&2
