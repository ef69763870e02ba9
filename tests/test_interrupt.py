"""Ctrl-C stops a large solve within about one multigrid cycle (the binding polls for signals
before every Newton step and every FGMRES iteration), and the library works afterwards."""

import os
import signal
import threading
import time

import pytest

import otmesh


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="POSIX signals")
def test_keyboard_interrupt_is_prompt():
    rho = otmesh.densities.ring(10, 200, 0.25)
    box = ((-0.5, 0.5),) * 3
    sent = {}

    def interrupt():
        sent["t"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    otmesh.solve(rho, n=97, domain=box)  # the first solve of a size also faults in its memory
    # Python's own Ctrl-C handler (a process started in the background of a non-interactive
    # shell, as CI's may be, inherits SIGINT ignored, and Python then installs none)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        timer = threading.Timer(0.5, interrupt)
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            otmesh.solve(rho, n=97, domain=box)  # about 2 s of work on this machine
        latency = time.perf_counter() - sent["t"]
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # one FGMRES iteration at 97^3 is about 0.05 s and a Newton state evaluation 0.04 s; a
    # multigrid setup, the longest stretch without a poll, about 0.1 s (measured at 129^3 after
    # a warm-up: 0.003-0.31 s over eight interrupt times; before, polled between Newton steps
    # only, up to 0.8 s)
    assert latency < 0.5, latency
    # and the next solve is unaffected
    m = otmesh.solve(rho, n=17, domain=box)
    assert m.converged
