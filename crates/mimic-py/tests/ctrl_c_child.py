"""One long call of the package, interrupted by SIGINT after a delay (run by
test_interrupt.py in a subprocess). Prints one JSON line: what the KeyboardInterrupt said.
Usage: python ctrl_c_child.py CALL DELAY_S"""
import json
import os
import signal
import sys
import threading
import time

import numpy as np

import mimic

CONFIGS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "configs")

CALLS = {
    "simulate": lambda: mimic.Network([1, 3, 2], [0.2, 0.6, 0.8]).simulate(np.array([0.0, 9e7])),
    "observe_many": lambda: mimic.Learner(1e-4, [0.5] * 3).observe_many(*RECORDING),
    "run": lambda: mimic.run(os.path.join(CONFIGS, "robot-flower.toml"), periods=2_000),
    "sweep": lambda: mimic.sweep([3, 13], 100_000),
    # 1000 motifs (ε small enough for them to switch): 10–30 s of work.
    "calibrate": lambda: mimic.calibrate(list(range(1, 1001)), [5.0] * 1000, epsilon=1e-9),
    "durations": lambda: mimic.durations(list(range(1, 1001)), [0.5] * 1000, epsilon=1e-9),
    "sweep_teacher": lambda: mimic.sweep_teacher(300, 1),
}

if __name__ == "__main__":
    call, delay = sys.argv[1], float(sys.argv[2])
    if call == "observe_many":
        # A long recording: a 3-neuron teacher repeated (the learner sees it as periodic).
        t = np.arange(0.05, 2000.0, 0.05)
        x = mimic.Network([1, 3, 2], [0.2, 0.6, 0.8]).simulate(t)
        reps = 400
        RECORDING = (np.concatenate([t + 2000.0 * k for k in range(reps)]), np.tile(x, (reps, 1)))
    sent = {}

    def interrupt():
        time.sleep(delay)
        sent["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt, daemon=True).start()
    try:
        CALLS[call]()
    except KeyboardInterrupt as e:
        print(json.dumps({
            "stopped_after_s": time.monotonic() - sent["at"],
            "rows": getattr(e, "rows", None),
        }))
        sys.exit(0)
    print(json.dumps({"finished": True}))
