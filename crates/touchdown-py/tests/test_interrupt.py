"""Ctrl-C interrupts a long study: SIGINT to a Python running `touchdown.sweep` raises
KeyboardInterrupt in it, long before the study would end."""

import signal
import subprocess
import sys
import time

# The child takes Ctrl-C as an interactive Python does, whatever its parent left: a process
# started in the background of a non-interactive shell inherits SIGINT ignored.
CODE = """
import signal, sys, time, touchdown
signal.signal(signal.SIGINT, signal.default_int_handler)
spec = {"sampling": "grid", "axis": [
    {"key": "aircraft.sink_speed", "start": 1.0, "stop": 4.0, "count": 1000},
    {"key": "control.yield_stress", "start": 0.0, "stop": 5e4, "count": 1000}]}
print("started", flush=True)
started = time.perf_counter()
try:
    touchdown.sweep(spec)
except KeyboardInterrupt:
    print(f"interrupted after {time.perf_counter() - started:.2f} s", flush=True)
    sys.exit(7)
print("finished", flush=True)
"""


def test_ctrl_c_interrupts_a_sweep():
    # 10^6 landings: minutes on this machine; the interrupt must come within seconds.
    child = subprocess.Popen(
        [sys.executable, "-c", CODE], stdout=subprocess.PIPE, text=True
    )
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    try:
        out, _ = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == 7, out
    assert out.startswith("interrupted after"), out
