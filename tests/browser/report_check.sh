#!/usr/bin/env bash
# The report of every shipped config, opened in a real browser (headless Chromium, installed
# with apt-get when missing): every picture loads, nothing overflows a 1280 px wide window, no
# text reads like Rust debug output. A screenshot of each report is kept beside it as
# report.png, in target/browser-reports/<config>/ (the CI artefacts). First the check itself is
# checked on a page made to fail it.
# Usage: tests/browser/report_check.sh [MIMIC_BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
if ! command -v chromium >/dev/null 2>&1; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium fonts-dejavu-core >/dev/null
fi
MIMIC_BUILD_EXTRA="--example custom_backend" source tests/mimic_binary.sh
led=$(dirname "$mimic")/examples/custom_backend
art=target/browser-reports
rm -rf "$art"
mkdir -p "$art"
chrome() {
  # --no-sandbox: CI runs as root. The virtual time budget lets the page finish loading.
  timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --allow-file-access-from-files --virtual-time-budget=20000 "$@" 2>/dev/null
}
# Prints the check's JSON for the report at $1 (an absolute path).
inspect() {
  chrome --window-size=1300,900 --dump-dom "file://$root/tests/browser/check.html?report=file://$1" |
    python3 -c 'import sys, re, html; m = re.search(r"<pre id=\"result\">(.*?)</pre>", sys.stdin.read(), re.S); print(html.unescape(m.group(1)) if m else "no result")'
}
# Fails (exit 1) naming what is wrong with the report whose check printed $2.
verdict() {
  python3 - "$1" "$2" <<'PY'
import json, sys
name, raw = sys.argv[1], sys.argv[2]
try:
    r = json.loads(raw)
except ValueError:
    sys.exit(f"{name}: the check page gave no result: {raw!r}")
problems = []
if r["images"] == 0:
    problems.append("no pictures")
if r["broken"]:
    problems.append(f"broken pictures: {r['broken']}")
if r["width"] > r["viewport"]:
    problems.append(f"overflows horizontally: {r['width']} px in a {r['viewport']} px window")
if r["debug"]:
    problems.append(f"Rust debug text: {r['debug']!r}")
if r.get("raw_markup"):
    problems.append(f"raw Markdown in a caption: {r['raw_markup']!r}")
if r.get("no_legend"):
    problems.append(f"pictures with data and no legend: {r['no_legend']}")
if r.get("silent"):
    problems.append(f"{r['silent']} sound players without a source")
if problems:
    sys.exit(f"{name}: " + "; ".join(problems))
print(f"{name}: {r['images']} pictures loaded, {r.get('sounds', 0)} sounds, {r['width']} px wide, {r['height']} px tall, no debug text or raw Markdown")
PY
}

# The check must catch what it looks for: a page with a broken picture, a 2000 px table, debug
# text and a caption of raw Markdown.
bad="$root/$art/self-test"
mkdir -p "$bad"
printf '%s' '<!doctype html><html><body><img src="data:image/svg+xml;base64,PHN2Zz4=" alt="broken.svg"><table style="width:2000px"><tr><td>iterations Some(3)</td></tr></table><figure><figcaption>like `mimic durations`: α_j</figcaption></figure></body></html>' > "$bad/report.html"
if verdict self-test "$(inspect "$bad/report.html")" 2>"$bad/verdict.txt"; then
  echo "the browser check passed a page made to fail it" >&2
  exit 1
fi
echo "self-test: the check refuses a bad page ($(cat "$bad/verdict.txt"))"

status=0
for cfg in configs/*.toml; do
  name=$(basename "$cfg" .toml)
  out="$root/$art/$name"
  runner=$mimic
  [ "$name" = custom-led ] && runner=$led
  # A run that learns less than it should exits 1 and still writes its report. A live config
  # learns from a stream made elsewhere (a plain-Python robot's poses, a sox melody).
  case "$name" in
    robot-flower-live)
      python3 tests/live/pose_stream.py --periods 9 2>/dev/null \
        | "$mimic" live "$cfg" --clock stream --quiet --out "$out" >/dev/null || [ $? -eq 1 ] ;;
    audio-melody-live)
      bash tests/live/melody_pcm.sh 20 \
        | "$mimic" live "$cfg" --clock stream --quiet --out "$out" >/dev/null || [ $? -eq 1 ] ;;
    *) "$runner" run "$cfg" --quiet --out "$out" || [ $? -eq 1 ] ;;
  esac
  result=$(inspect "$out/report.html")
  if ! verdict "$name" "$result"; then
    status=1
  fi
  height=$(python3 -c 'import json,sys; print(min(json.loads(sys.argv[1]).get("height", 4000), 16000))' "$result" 2>/dev/null || echo 4000)
  chrome --window-size=1280,"$height" --screenshot="$out/report.png" "file://$out/report.html" >/dev/null
  [ -s "$out/report.png" ] || { echo "$name: no screenshot" >&2; status=1; }
done
exit $status
