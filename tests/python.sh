#!/usr/bin/env bash
# The Python package: built by maturin with `pip install`, installed in a virtual environment,
# and its tests (the API against the CLI's JSON, errors, Ctrl-C, the notebook, the Dask example
# on two local workers) run with pytest. Usage: tests/python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check "./crates/mimic-py[test]"
"$work/venv/bin/python" -c "import mimic; print(mimic.durations([1,2,3], [0.2,0.6,0.8]))"
"$work/venv/bin/python" -m pytest -q crates/mimic-py/tests
