#!/usr/bin/env bash
# The public API of every library crate, listed from rustdoc's JSON (tests/api/listing.py)
# and compared with the listing kept in tests/api/: a change to the API shows in review as a
# change of these files. `--bless` writes the listings instead.
# rustdoc's JSON output is unstable: RUSTC_BOOTSTRAP=1 lets the stable toolchain write it, as
# cargo-semver-checks does; only the fields listing.py reads are relied on.
# Usage: tests/api/check.sh [--bless]
set -euo pipefail
cd "$(dirname "$0")/../.."
declare -A libs=(
  [mimic-wlc]=wlc [mimic-learning]=learning [mimic-engine]=engine
  [mimic-motifs-robot]=motifs_robot [mimic-motifs-audio]=motifs_audio [mimic-motifs-midi]=motifs_midi [mimic-cli]=mimic
)
failed=0
for package in mimic-wlc mimic-learning mimic-engine mimic-motifs-robot mimic-motifs-audio mimic-motifs-midi mimic-cli; do
  lib=${libs[$package]}
  RUSTC_BOOTSTRAP=1 cargo rustdoc --quiet -p "$package" --lib -- \
    -Z unstable-options --output-format json
  listing=$(python3 tests/api/listing.py "target/doc/$lib.json")
  if [ "${1:-}" = --bless ]; then
    printf '%s\n' "$listing" > "tests/api/$lib.txt"
  elif ! diff -u "tests/api/$lib.txt" <(printf '%s\n' "$listing") > "target/api-$lib.diff"; then
    echo "the public API of $package changed (tests/api/$lib.txt; run tests/api/check.sh --bless if meant):"
    cat "target/api-$lib.diff"
    failed=1
  fi
done
exit $failed
