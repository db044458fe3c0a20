"""The GIL is released during long calls; Ctrl-C stops them cleanly; memory stays bounded."""

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

import mecanum_mrac as mm


def test_two_threads_simulate_at_once_and_agree():
    scenario = mm.Scenario.load("paper-slope").set("sim.duration", 4)
    results = [None, None]
    inside = [0]
    overlap = [False]
    lock = threading.Lock()

    def work(i):
        with lock:
            inside[0] += 1
        results[i] = mm.simulate(scenario)
        with lock:
            inside[0] -= 1

    watcher_stop = threading.Event()

    def watch():
        # Runs while both work: it would not get the GIL for the whole call if simulate held it.
        while not watcher_stop.is_set():
            with lock:
                if inside[0] == 2:
                    overlap[0] = True
            time.sleep(0.001)

    w = threading.Thread(target=watch)
    w.start()
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    watcher_stop.set()
    w.join()
    assert overlap[0], "the two calls never ran at the same time"
    for name in results[0]:
        assert np.array_equal(results[0][name], results[1][name], equal_nan=True)


def _rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_thousand_runs_do_not_leak():
    scenario = mm.Scenario.load("paper-flat").set("sim.duration", 0.05)
    for _ in range(100):
        mm.simulate(scenario)
    before = _rss_bytes()
    for _ in range(1000):
        run = mm.simulate(scenario)
        assert len(run.t) == 6
    grown = _rss_bytes() - before
    # Each run holds ~1.5 kB of arrays; a leak of them alone would be 1.5 MB, of the Run objects far more.
    assert grown < 8 * 1024 * 1024, f"RSS grew by {grown / 1e6:.1f} MB over 1,000 runs"


CTRL_C_DURING_A_SWEEP = r"""
import os, signal, sys, tempfile, threading, time
import mecanum_mrac as mm
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
before = set(os.listdir(tempfile.gettempdir()))
start = time.monotonic()
try:
    mm.sweep("paper-slope", {"controller.k[*]": "lin:20:200:400"}, jobs=2)
except KeyboardInterrupt:
    left = set(os.listdir(tempfile.gettempdir())) - before
    print(f"interrupted after {time.monotonic() - start:.2f} s; left {sorted(left)}")
    # A second call works: the stop was forgotten.
    assert len(mm.simulate("paper-flat", overrides={"sim.duration": 0.1}).t) == 11
    sys.exit(0)
print("not interrupted")
sys.exit(1)
"""


def test_ctrl_c_during_a_sweep_raises_keyboard_interrupt_and_leaves_nothing(tmp_path):
    env = dict(os.environ, TMPDIR=str(tmp_path))
    done = subprocess.run([sys.executable, "-c", CTRL_C_DURING_A_SWEEP], capture_output=True, text=True,
                          env=env, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    line = done.stdout.strip().splitlines()[-1]
    assert line.endswith("left []"), line
    seconds = float(line.split()[2])
    # Ctrl-C at 1 s; the 400-point sweep takes far longer than the few seconds allowed here.
    assert 0.9 < seconds < 6.0, line
