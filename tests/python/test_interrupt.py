"""Ctrl-C: SIGINT during Problem.solve stops planning and raises KeyboardInterrupt, with the plan
found so far in Problem.last_plan."""

import os
import signal
import threading
import time

import pytest

import gbt

# The planner would run this long without the interrupt; the test only checks that it stopped
# long before (no timing is asserted beyond that).
SECONDS = 120.0


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
def test_sigint_stops_solve(env1):
    problem = gbt.Problem(env1)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            problem.solve(SECONDS)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert elapsed < SECONDS / 2
    plan = problem.last_plan
    assert plan is not None
    assert plan.iterations > 0 and plan.planning_time < SECONDS / 2
    # The problem can plan again afterwards.
    assert problem.solve(600.0, max_iterations=200).iterations == 200
