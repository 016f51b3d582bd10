#!/usr/bin/env bash
# Every package packs (`cargo package`: metadata, file lists, versions on path dependencies,
# READMEs and licences), and the seven .crate files, unpacked, compile together as crates.io
# would serve them: a workspace of the unpacked mimic-cli whose mimic-* dependencies are
# patched to the unpacked packages, checked offline. This is what `cargo package`'s own
# verification proves, at a fifth of its cost (it rebuilds each package's chain again).
# Usage: tests/packages.sh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
cargo package --workspace --allow-dirty --no-verify --quiet
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)
packages=(mimic-wlc mimic-learning mimic-engine mimic-motifs-robot mimic-motifs-audio mimic-motifs-midi mimic-cli)
for p in "${packages[@]}"; do
  tar -xzf "target/package/$p-$version.crate" -C "$work"
  # Nothing of the repository beyond what the package lists.
  test -f "$work/$p-$version/LICENSE-MIT" && test -f "$work/$p-$version/LICENSE-APACHE"
  test -f "$work/$p-$version/README.md"
done
{
  echo '[workspace]'
  echo "members = [\"mimic-cli-$version\"]"
  echo 'resolver = "3"'
  echo '[patch.crates-io]'
  for p in "${packages[@]}"; do
    [ "$p" = mimic-cli ] || echo "$p = { path = \"$p-$version\" }"
  done
  # The repository's dev profile, so that the dependencies checked by clippy serve again.
  sed -n '/^\[profile.dev\]/,/^debug = false/p' Cargo.toml
} > "$work/Cargo.toml"
cp Cargo.lock "$work/Cargo.lock"
# Fresh times: cargo would take the packages, at paths it has seen, for checked already.
find "$work" -type f -exec touch {} +
# Every target (the benches turn wlc's `dense` on), then the library alone (wlc without it).
CARGO_TARGET_DIR="$root/target" cargo check --quiet --offline \
  --manifest-path "$work/Cargo.toml" --workspace --all-targets
CARGO_TARGET_DIR="$root/target" cargo check --quiet --offline \
  --manifest-path "$work/Cargo.toml" --workspace --lib
echo "packages: ${#packages[@]} packed; their .crate files check together (version $version)"
