# Sourced by the test scripts from the repository's root: sets `mimic` to the binary given as
# the script's first argument (made absolute), else builds the debug binary (and any extra
# targets passed in MIMIC_BUILD_EXTRA, e.g. "--example custom_backend") and uses that.
mimic=${1:-}
if [ -z "$mimic" ]; then
  # shellcheck disable=SC2086
  cargo build --quiet --bin mimic ${MIMIC_BUILD_EXTRA:-}
  mimic=target/debug/mimic
fi
case "$mimic" in /*) ;; *) mimic=$(pwd)/$mimic ;; esac
