#!/usr/bin/env bash
# The Python package's tests: a virtual environment (target/python-venv) with the pinned test
# requirements, the package installed as a user installs it (`pip install ./crates/touchdown-py`,
# which builds it with maturin), then pytest against the command at $TOUCHDOWN_EXE
# (default target/release/touchdown). With --install-only, it stops before pytest (the
# benchmarks use the same environment).
set -euo pipefail
cd "$(dirname "$0")/../../.."
venv=target/python-venv
requirements=crates/touchdown-py/tests/requirements.txt
if [ ! -x "$venv/bin/python" ] || ! cmp -s "$requirements" "$venv/requirements.txt"; then
    rm -rf "$venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check -r "$requirements"
    cp "$requirements" "$venv/requirements.txt"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check ./crates/touchdown-py
if [ "${1:-}" = "--install-only" ]; then
    exit 0
fi
export TOUCHDOWN_EXE="${TOUCHDOWN_EXE:-$PWD/target/release/touchdown}"
"$venv/bin/python" -m pytest -q -p no:cacheprovider crates/touchdown-py/tests
