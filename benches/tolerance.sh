#!/usr/bin/env bash
# The tolerance table of the README ("Learning from a sensor"): builds mimic, makes a virtual
# environment with numpy and SciPy, and runs benches/tolerance.py with its arguments.
#   bash benches/tolerance.sh [--teachers 20] [--grid full|quick]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
venv=target/tolerance/venv
[ -x "$venv/bin/python" ] || { python3 -m venv "$venv"; "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy; }
"$venv/bin/python" benches/tolerance.py "$@"
