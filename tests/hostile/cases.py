"""The hostile inputs of the second reliability pass, re-run: each case's exit status, the first
line of its message, its wall time and peak memory (`/usr/bin/time`), as a Markdown table.

Usage: python3 tests/hostile/cases.py [MIMIC_BINARY]   (default target/release/mimic)
Cases that need a signal send it after a delay; the time is then how long the process took to
end after it. Plain Python 3, sox not needed.
"""
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MIMIC = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/release/mimic"))
WORK = tempfile.mkdtemp(prefix="mimic-hostile-")
PAIR = "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n"
ROBOT = ('[backend]\nkind = "robot"\n{extra}[[backend.motifs]]\nkind = "straight"\nspeed_mps = 0.1\n'
         '[[backend.motifs]]\nkind = "left"\nspeed_mps = 0.1\nradius_m = 0.2\n'
         '[[backend.motifs]]\nkind = "right"\nspeed_mps = 0.1\nradius_m = 0.2\n')
rows = []


def write(name, text, mode="w"):
    path = os.path.join(WORK, name)
    with open(path, mode) as f:
        f.write(text)
    return path


def wav(name, rate, bits, frames, value=0.3):
    """A mono PCM WAV (8, 16 or 24 bits) written by hand: its header may say what it likes."""
    width = bits // 8
    data = bytearray()
    for k in range(frames):
        v = value * (1 if (k // 20) % 2 else -1)
        q = int(v * (2 ** (bits - 1) - 1))
        data += (q + 128).to_bytes(1, "little") if bits == 8 else q.to_bytes(width, "little", signed=True)
    header = b"RIFF" + struct.pack("<I", 36 + len(data)) + b"WAVEfmt " + struct.pack(
        "<IHHIIHH", 16, 1, 1, rate, rate * width, width, bits) + b"data" + struct.pack("<I", len(data))
    return write(name, header + bytes(data), "wb")


def descendants(pid):
    """Every process below `pid` (Linux /proc)."""
    out = []
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            for child in open(f"/proc/{pid}/task/{task}/children").read().split():
                out += [int(child)] + descendants(int(child))
    except OSError:
        pass
    return out


def case(label, args, stdin=None, stdout=subprocess.DEVNULL, shell=None, sig=None, after=None):
    """Run one case under /usr/bin/time; `shell` runs a shell line instead (for pipes and
    redirections). A signal goes to the processes under `time`, as a terminal's Ctrl-C would."""
    timing = os.path.join(WORK, "time.txt")
    cmd = ["/usr/bin/time", "-f", "%e %M", "-o", timing]
    cmd += ["sh", "-c", shell] if shell else [MIMIC] + args
    start = time.time()
    p = subprocess.Popen(cmd, cwd=WORK, stdin=stdin, stdout=stdout, stderr=subprocess.PIPE,
                         env=dict(os.environ, MIMIC=MIMIC))
    waited = None
    if sig:
        time.sleep(after)
        for child in descendants(p.pid):
            try:
                os.kill(child, sig)
            except ProcessLookupError:
                pass
        waited = time.time()
    try:
        _, err = p.communicate(timeout=900)
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
    end = time.time()
    try:
        secs, kb = open(timing).read().split()[-2:]
    except (OSError, ValueError):
        secs, kb = f"{end - start:.2f}", "0"
    lines = [l for l in err.decode(errors="replace").splitlines()
             if l.strip() and not l.startswith("Command ")]
    msg = lines[0] if lines else ""
    # time reports a child killed by a signal as its own status 128 + n.
    shown = f"{end - waited:.2f} after the signal" if waited else secs
    rows.append((label, p.returncode, msg[:150].replace("|", "\\|"), shown, int(kb) // 1024))


def quiet(args):
    subprocess.run([MIMIC] + args, cwd=WORK, stdout=subprocess.DEVNULL)


def main():
    os.chdir(WORK)
    # Panics before: output failures.
    case("check > /dev/full", [], shell=f'"$MIMIC" check {ROOT}/configs/paper-3-neurons.toml > /dev/full')
    case("run --json | true", [], shell=f'"$MIMIC" run {ROOT}/configs/paper-3-neurons.toml --json --out r1 | true')
    case("durations | head -1", [], shell='"$MIMIC" durations --order 1,3,2 --alpha 0.2,0.6,0.8 | head -1 >/dev/null')
    case("error 2>/dev/full", [], shell='"$MIMIC" check nothing.toml 2>/dev/full; echo "exit $?" >&2')
    # Files that cannot be read.
    write("p1e20.csv", "t,x,y\n" + "".join(f"{k * 1e-20},{k * 1e-3},0\n" for k in range(50)))
    write("p1e20.toml", '[teacher]\npath = "p1e20.csv"\n' + ROBOT.format(extra=""))
    case("path step 1e-20 s", ["check", "p1e20.toml"])
    for bits in (8, 24):
        wav(f"zero{bits}.wav", 0, bits, 100)
        write(f"zero{bits}.toml", f'[teacher]\nrecording = "zero{bits}.wav"\n[backend]\nkind = "audio"\n'
              '[[backend.motifs]]\nkind = "tone"\nhz = 440\n[[backend.motifs]]\nkind = "tone"\nhz = 660\n'
              '[[backend.motifs]]\nkind = "tone"\nhz = 880\n')
        case(f"{bits}-bit WAV at 0 Hz", ["check", f"zero{bits}.toml"])
    write("zero.toml", '[teacher]\nactivity = "/dev/zero"\n')
    case("activity = /dev/zero", ["check", "zero.toml"])
    write("zpath.toml", '[teacher]\npath = "/dev/zero"\n' + ROBOT.format(extra=""))
    case("path = /dev/zero", ["check", "zpath.toml"])
    case("check /dev/zero", ["check", "/dev/zero"])
    case("sweep merge /dev/zero", ["sweep", "merge", "/dev/zero", "--out", "m.csv"])
    os.mkfifo(os.path.join(WORK, "fifo.toml"))
    case("check FIFO", ["check", "fifo.toml"])
    # Work bounded.
    seen = open(f"{ROOT}/configs/robot-flower-seen.toml").read()
    write("seen1e6.toml", seen.replace("[run]", "[run]\nsample_rate_hz = 1e6"))
    case("check observe=behaviour at 1e6 Hz", ["check", "seen1e6.toml"])
    flower = open(f"{ROOT}/configs/robot-flower.toml").read()
    import re
    write("fast.toml", re.sub(r"control_rate_hz = [0-9.]+", "control_rate_hz = 10000", flower)
          .replace("periods = 10", "periods = 2"))
    case("flower at 10 kHz control, 2 periods", ["run", "fast.toml", "--quiet", "--out", "fast"])
    big = [str(j) for j in range(1, 2001)]
    write("n2000.toml", f"[network]\nepsilon = 1e-12\n[teacher]\norder = [{', '.join(big)}]\n"
          f"alpha = [{', '.join(['0.5'] * 2000)}]\n[learner]\n[run]\nsample_rate_hz = 0.05\n")
    case("check n = 2000", ["check", "n2000.toml"])
    write("n2000full.toml", open("n2000.toml").read().replace("epsilon = 1e-12", 'epsilon = 1e-12\nintegration = "full"'))
    case("check n = 2000 full, SIGINT at 2 s", ["check", "n2000full.toml"], sig=signal.SIGINT, after=2)
    case("run n = 2000 full, SIGTERM at 2 s", ["run", "n2000full.toml", "--quiet", "--out", "n2k"],
         sig=signal.SIGTERM, after=2)
    huge = [str(j) for j in range(1, 1_000_001)]
    write("n1e6.toml", f"[network]\nepsilon = 1e-12\n[teacher]\norder = [{', '.join(huge)}]\n"
          f"alpha = [{', '.join(['0.5'] * 1_000_000)}]\n")
    case("check n = 10^6", ["check", "n1e6.toml"])
    order = ",".join(str(j) for j in range(1, 5001))
    case("durations n = 5000", ["durations", "--order", order, "--alpha", ",".join(["0.5"] * 5000),
                                "--epsilon", "1e-12"])
    case("sweep --n 1000 --count 1, SIGINT at 3 s", ["sweep", "--n", "1000", "--count", "1", "--quiet",
                                                    "--out", "big.csv"], sig=signal.SIGINT, after=3)
    write("seenlong.toml", seen.replace("periods = 10", "periods = 400"))
    case("observe=behaviour pre-render, SIGINT at 2 s", ["run", "seenlong.toml", "--quiet", "--out", "sl"],
         sig=signal.SIGINT, after=2)
    case("drive >&- (as > /dev/null: until --seconds)", [],
         shell=f'"$MIMIC" drive {ROOT}/configs/robot-flower.toml --seconds 2 >&-')
    case("drive > /dev/full", [], shell=f'"$MIMIC" drive {ROOT}/configs/robot-flower.toml --seconds 2 > /dev/full')
    os.mkfifo(os.path.join(WORK, "stall"))
    reader = subprocess.Popen(["sh", "-c", f"exec sleep 60 < {WORK}/stall"])
    case("drive into a stalled reader, SIGINT at 3 s", [], shell=f'exec "$MIMIC" drive {ROOT}/configs/robot-flower.toml --rate-hz 1000 > stall',
         sig=signal.SIGINT, after=3)
    reader.kill()
    # Wrong successes before.
    act = "t,x1,x2,x3\n" + "".join(
        f"{k * 0.1},{1e300 if (k // 30) % 3 == 0 else 1e290},{1e300 if (k // 30) % 3 == 1 else 1e290},"
        f"{1e300 if (k // 30) % 3 == 2 else 1e290}\n" for k in range(900))
    write("huge.csv", act)
    write("huge.toml", '[teacher]\nactivity = "huge.csv"\n[learner]\n')
    case("activity ×1e300", ["run", "huge.toml", "--quiet", "--out", "huge"])
    write("fastpath.csv", "t,x,y\n" + "".join(f"{k * 0.1},{10.0 * k},{0.01 * (k % 7)}\n" for k in range(600)))
    write("fastpath.toml", '[teacher]\npath = "fastpath.csv"\n' + ROBOT.format(extra=""))
    case("path 1000× faster than its motifs", ["check", "fastpath.toml"])
    write("rate.toml", PAIR + ROBOT.format(extra="control_rate_hz = 1e-300\n"))
    case("control_rate_hz = 1e-300", ["check", "rate.toml"])
    tone = ('[backend]\nkind = "audio"\n[[backend.motifs]]\nkind = "tone"\nhz = {hz}\n'
            '[[backend.motifs]]\nkind = "tone"\nhz = 440\n[[backend.motifs]]\nkind = "tone"\nhz = 660\n')
    write("tone.toml", PAIR + tone.format(hz="5e-324"))
    case("tone at 5e-324 Hz", ["check", "tone.toml"])
    wav("silent.wav", 8000, 16, 8000, value=0.0)
    write("silent.toml", PAIR + tone.format(hz=440).replace('kind = "tone"\nhz = 440\n[[backend.motifs]]',
                                                           'kind = "clip"\npath = "silent.wav"\n[[backend.motifs]]', 1))
    case("silent clip", ["check", "silent.toml"])
    write("pair.toml", PAIR + "[learner]\n")
    quiet(["run", f"{ROOT}/configs/paper-3-robots.toml", "--quiet", "--out", "learned"])
    s = json.load(open("learned/summary.json"))
    s["learner"]["order"] = [1.9, 3, 2]
    json.dump(s, open("learned/summary.json", "w"))
    case("--learned with order 1.9", ["drive", "--learned", "learned", "--seconds", "1"])
    s["learner"]["order"] = [1, 3, 2]
    s["network"]["time_scale_s"] = 5e-324
    json.dump(s, open("learned/summary.json", "w"))
    case("--learned with time_scale_s 5e-324", ["drive", "--learned", "learned", "--seconds", "1"])
    # Data lost before.
    write("precious.txt", "mine\n")
    case("sweep --out precious.txt", ["sweep", "--n", "3", "--count", "1", "--quiet", "--out", "precious.txt"])
    quiet(["sweep", "--n", "3,4", "--count", "3", "--seed", "1", "--quiet", "--out", "s.csv"])
    case("sweep with other options into a finished CSV", ["sweep", "--n", "3", "--count", "2", "--quiet", "--out", "s.csv"])
    for k in (1, 2):
        quiet(["sweep", "--n", "3,4", "--count", "3", "--seed", "1", "--shard", f"{k}/2",
               "--quiet", "--out", f"p{k}.csv"])
    quiet(["sweep", "--n", "3,4", "--count", "3", "--seed", "9", "--shard", "2/2", "--quiet", "--out", "q2.csv"])
    case("sweep merge of parts of two sweeps", ["sweep", "merge", "p1.csv", "q2.csv", "--out", "m1.csv"])
    lines = open("p2.csv").read().splitlines(True)
    write("short.csv", "".join(lines[:-1]))
    case("sweep merge, a part missing its last teacher", ["sweep", "merge", "p1.csv", "short.csv", "--out", "m2.csv"])
    write("forged.csv", lines[0] + lines[1].replace(lines[1].split(",")[0], "999999", 1))
    case("sweep merge, a forged row n = 999999", ["sweep", "merge", "p1.csv", "forged.csv", "--out", "m3.csv"])
    quiet(["run", "pair.toml", "--quiet", "--out", "x"])
    write("x/NOTES.txt", "mine\n")
    case("rerun into a folder with NOTES.txt", ["run", "pair.toml", "--quiet", "--out", "x"])
    rows[-1] = rows[-1][:2] + (rows[-1][2] or ("NOTES.txt kept" if os.path.exists("x/NOTES.txt") else "NOTES.txt LOST"),) + rows[-1][3:]
    case("render x/learned.toml --out x", ["render", "x/learned.toml", "--quiet", "--out", "x"])
    # Messages.
    write("dt.toml", "[network]\nepsilon = 1979-05-27T07:32:00Z\n" + PAIR)
    case("a date-time for ε", ["check", "dt.toml"])
    write("aot.toml", "[[teacher]]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n")
    case("[[teacher]]", ["check", "aot.toml"])
    write("body.toml", PAIR + ROBOT.format(extra="arena_m = [4, 4]\n") + "[backend.platform]\nbody_radius_m = 9.99\n")
    case("body_radius_m = 9.99", ["check", "body.toml"])
    write("eps.toml", "[network]\nepsilon = 0.49999999999999994\n" + PAIR)
    case("ε = 0.49999999999999994", ["check", "eps.toml"])
    case("sweep --epsilon 0.4 --n 13", ["sweep", "--epsilon", "0.4", "--n", "13", "--count", "1", "--quiet", "--out", "e.csv"])
    write("dur.toml", "[teacher]\norder = [1, 3, 2]\ndurations_s = [1e300, 1e300, 1e300]\n")
    case("durations_s = 1e300", ["check", "dur.toml"])
    write("out.toml", PAIR + '[run]\nout = ""\n')
    case('run.out = ""', ["run", "out.toml", "--quiet"])
    case("--seed -1", ["run", "pair.toml", "--seed", "-1", "--quiet", "--out", "sd"])
    print("| case | exit | message (first line) | time s | peak MB |")
    print("|---|---|---|---|---|")
    for label, code, msg, secs, mb in rows:
        print(f"| {label} | {code} | {msg} | {secs} | {mb} |")


if __name__ == "__main__":
    main()
