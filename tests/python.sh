#!/usr/bin/env bash
# The Python package: a wheel built by `maturin build --release` (its tag manylinux, the
# licence files inside), installed with its test extra in a fresh virtual environment, and its
# tests (the API against the CLI's JSON, bad input, Ctrl-C on each long call, pickling, the
# notebook, the Dask example on two local workers) run with pytest. Usage: tests/python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/build"
"$work/build/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2"
start=$(date +%s)
# From the package's folder, so that its .cargo/config.toml puts the build in target/python.
(cd crates/mimic-py && "$work/build/bin/maturin" build --release --quiet --out "$work/dist")
echo "python.sh: the wheel built in $(( $(date +%s) - start )) s"
wheel=$(ls "$work"/dist/*.whl)
case "$(basename "$wheel")" in
  mimic_motifs-*-manylinux*) ;;
  *) echo "python.sh: $(basename "$wheel") is not a manylinux wheel" >&2; exit 1 ;;
esac
for licence in LICENSE-MIT LICENSE-APACHE; do
  if ! "$work/build/bin/python" -m zipfile -l "$wheel" | grep -q "licenses/$licence"; then
    echo "python.sh: $(basename "$wheel") carries no $licence" >&2; exit 1
  fi
done
if [ -e crates/mimic-py/target ]; then
  echo "python.sh: the build wrote crates/mimic-py/target inside the source tree" >&2; exit 1
fi
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check "$wheel[test]"
"$work/venv/bin/python" -c "import mimic; print(mimic.durations([1,2,3], [0.2,0.6,0.8]))"
"$work/venv/bin/python" -m pytest -q crates/mimic-py/tests
