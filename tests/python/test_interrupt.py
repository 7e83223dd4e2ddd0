# SPDX-License-Identifier: BSD-3-Clause
"""Ctrl-C in a long Study.run: KeyboardInterrupt within a block of trials, the
engine's threads ended, the interpreter intact (the child exits by the exception)."""
import os
import signal
import subprocess
import sys
import time

from conftest import CONFIGS

# A run of minutes (raw noise: every sample drawn), announced once it has begun.
CHILD = f"""
import sys, threading, time
import mpcal
study = mpcal.Study.from_yaml({str(CONFIGS / "table1.yaml")!r})
study.set("noise_generation", "raw")
threading.Timer(0.3, lambda: print("running", flush=True)).start()
try:
    study.run(trials=10**7, threads=2, progress=False)
except KeyboardInterrupt:
    print("interrupted", threading.active_count(), flush=True)
    raise
"""


def test_sigint_raises_keyboard_interrupt_within_a_second():
    child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline() == "running\n"
        time.sleep(0.2)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=10)
        elapsed = time.monotonic() - sent
    finally:
        child.kill()
    # one thread left: the main one (the worker joined, the timer's done)
    assert out == "interrupted 1\n", (out, err)
    assert err.rstrip().endswith("KeyboardInterrupt"), err
    assert child.returncode != 0
    # a block of raw Table 1 trials is ~0.1 s of a core; 2 s leaves room for a
    # loaded machine
    assert elapsed < 2.0, elapsed
