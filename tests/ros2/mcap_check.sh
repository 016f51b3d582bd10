#!/usr/bin/env bash
# robot.mcap read by the readers ROS tooling uses: the Python `mcap` and `mcap-ros2-support`
# packages (installed with pip into a virtual environment here) decode a flower run and every
# message is checked against its CSVs; `mimic drive`'s lines against the MCAP's commands.
# Usage: tests/ros2/mcap_check.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check mcap mcap-ros2-support
cargo run --quiet -- run configs/robot-flower.toml --out "$work/run" --periods 5 --quiet
test -f "$work/run/robot.mcap"
cargo run --quiet -- drive configs/robot-flower.toml --seconds 4 > "$work/drive.jsonl"
"$work/venv/bin/python" tests/ros2/check_mcap.py "$work/run" "$work/drive.jsonl"
