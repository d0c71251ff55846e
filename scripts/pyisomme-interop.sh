#!/usr/bin/env bash
# ISO-MME interop with a real client of the format: pyisomme (PyPI) writes a test that
# nap reads, nap writes one that pyisomme reads (crates/nap-io/tests/pyisomme.rs drives
# scripts/pyisomme_interop.py).
#
# The Python is $NAP_PYISOMME_PYTHON if set; otherwise a virtual environment at
# $NAP_PYISOMME_VENV (default target/pyisomme-venv) is made once with the pinned
# pyisomme (about a minute and 860 MB: pyisomme pulls numpy, pandas, scipy, astropy,
# matplotlib, plotly, numba).
set -euo pipefail
cd "$(dirname "$0")/.."

PYISOMME_VERSION=1.1.0
if [ -z "${NAP_PYISOMME_PYTHON:-}" ]; then
    venv=${NAP_PYISOMME_VENV:-target/pyisomme-venv}
    # Absolute: the test runs from its crate's folder, not from here.
    case $venv in /*) ;; *) venv=$PWD/$venv ;; esac
    if ! "$venv/bin/python" -c "import pyisomme" 2>/dev/null; then
        python3 -m venv "$venv"
        "$venv/bin/pip" install --quiet --disable-pip-version-check "pyisomme==$PYISOMME_VERSION"
    fi
    NAP_PYISOMME_PYTHON=$venv/bin/python
fi
export NAP_PYISOMME_PYTHON
cargo test -p nap-io --test pyisomme -- --nocapture
