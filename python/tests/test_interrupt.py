"""Callbacks and Ctrl-C: the progress callback is called after every step; a KeyboardInterrupt
(SIGINT sent from another thread) during a continuation stops it after the current step and
returns the partial diagram marked interrupted; an exception in the callback stops the run and
is raised."""
import os
import signal
import threading

import pytest

import swimcont


@pytest.fixture(scope="module")
def start():
    model = swimcont.load_model("nlink", links=3, omega=2, A_1=0.5, A_2=0, k_1=0.01, k_2=1)
    s = swimcont.solve_orbit(model, symmetry="symmetric", transient_periods=5, ntst=50)
    assert s.converged
    return s


def test_callback_sees_every_step(start):
    reports = []
    d = swimcont.continuation(start, parameter="omega", range=(1.9, 2.1), direction="up", callback=reports.append)
    steps = [r for r in reports if not r["finished"]]
    assert len(steps) == len(d.branches[0])  # every point, the start included
    assert [r["parameter"] for r in steps] == list(d.branches[0].parameter)
    assert sum(r["finished"] for r in reports) == len(d.branches)


def test_keyboard_interrupt_returns_the_partial_diagram(start):
    steps = []

    def on_step(report):
        steps.append(report)
        if len(steps) == 5:
            # Ctrl-C as the terminal sends it, from another thread while the library computes.
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()

    d = swimcont.continuation(start, parameter="omega", range=(0.085, 10), scale="log", callback=on_step)
    assert d.interrupted
    assert not d.complete
    assert any(b.stop is swimcont.StopReason.interrupted for b in d.branches)
    # Stopped within a few steps of the signal, with the points computed so far.
    assert 5 <= len(steps) <= 8
    assert len(d.branches[0]) >= 5
    # The interpreter goes on normally afterwards.
    again = swimcont.continuation(start, parameter="omega", range=(1.95, 2.05), direction="up")
    assert again.complete and not again.interrupted


def test_an_exception_in_the_callback_stops_the_run_and_is_raised(start):
    def fail(report):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        swimcont.continuation(start, parameter="omega", range=(0.085, 10), scale="log", callback=fail)


def test_progress_bar_runs_without_tqdm_or_with_it(start, capsys):
    d = swimcont.continuation(start, parameter="omega", range=(1.95, 2.05), direction="up", progress=True)
    assert d.complete
