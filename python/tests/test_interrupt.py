"""Callbacks and Ctrl-C: the progress callback is called after every step; a KeyboardInterrupt
(SIGINT sent from another thread) during a continuation stops it after the current step and
returns the partial diagram marked interrupted; an exception in the callback stops the run and
is raised."""
import os
import signal
import threading
import time

import numpy as np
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
            # Ctrl-C as the terminal sends it, from another thread; joined, so that the signal is
            # pending when this step's callback returns.
            sender = threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT))
            sender.start()
            sender.join()

    d = swimcont.continuation(start, parameter="omega", range=(0.085, 10), scale="log", callback=on_step)
    assert d.interrupted
    assert not d.complete
    assert any(b.stop is swimcont.StopReason.interrupted for b in d.branches)
    # Stopped after the step of the signal, with the points computed so far.
    assert len(steps) == 5
    assert len(d.branches) == 1 and len(d.branches[0]) in (5, 6)
    assert d.branches[0].stop is swimcont.StopReason.interrupted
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


def test_the_gil_is_released_while_the_library_computes(start):
    # solve_orbit (no callback takes the GIL back) runs in a second thread while this one wakes
    # every millisecond and looks whether it has returned. With the GIL held through the call,
    # this thread could not run between its start and its end: it would see it running at most
    # once or twice (before the call took the GIL); released, about once per millisecond.
    model = start.orbit.model
    state = {"entered": False, "left": False}

    def solve():
        state["entered"] = True
        swimcont.solve_orbit(model, transient_periods=200)
        state["left"] = True

    worker = threading.Thread(target=solve)
    worker.start()
    while not state["entered"]:
        time.sleep(0.0005)
    seen_running = 0
    while not state["left"]:
        seen_running += 1
        time.sleep(0.001)
    worker.join()
    assert seen_running > 10


def test_keyboard_interrupt_stops_a_simulation_after_its_period():
    model = swimcont.load_model("nlink", links=3, omega=1, A_1=0.5, k_1=1)

    def on_period(report):
        if report["period"] == 3:
            sender = threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT))
            sender.start()
            sender.join()

    sim = swimcont.simulate(model, periods=100, until_converged=False, callback=on_period)
    assert sim.interrupted and sim.stop is swimcont.SimulationStop.interrupted
    assert list(sim.periods.period_index) == [1, 2, 3]


def test_two_threads_on_one_model_give_the_sequential_results(start):
    # The GIL is released while the library computes, so the module serialises the runs of one
    # model instance (two threads on it must not share its evaluations).
    def run():
        return swimcont.continuation(start, parameter="omega", range=(1.5, 2.5), direction="both")

    alone = run()
    results = [None, None]

    def worker(k):
        results[k] = run()

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert [b.parameter.tolist() for b in r.branches] == [b.parameter.tolist() for b in alone.branches]
        assert [b["V_bar"].tolist() for b in r.branches] == [b["V_bar"].tolist() for b in alone.branches]


def test_a_callback_may_use_the_model_of_its_run(start):
    model = start.orbit.model
    seen = []

    def on_step(report):
        if len(seen) < 2:
            seen.append(swimcont.solve_orbit(model, transient_periods=1, ntst=10, omega=report["parameter"]).status)

    swimcont.continuation(start, parameter="omega", range=(1.9, 2.1), direction="up", callback=on_step)
    assert seen == [swimcont.OrbitStatus.converged] * 2


def test_keyboard_interrupt_during_a_sweep_returns_the_finished_cells():
    """Ctrl-C (here raised by the progress callback after the first cell) starts no new cell; the
    finished cells are returned, the others marked not_run. The worker goes on while the report
    travels to the callback, so the cells it has taken by then finish too (3 of these fast cells
    once, on a loaded machine): the test asks for a prefix of completed cells and most not run."""
    model = swimcont.load_model("duffing", omega=1.0, c=0.2, k=1.0, b=0.1, A=0.5)
    amplitudes = list(np.linspace(0.25, 2.0, 24))

    def stop(report):
        raise KeyboardInterrupt

    s = swimcont.sweep(model, {"A": amplitudes}, job="orbit", jobs=1, callback=stop,
                       transient_periods=30, ntst=40, ncol=4)
    assert s.interrupted
    status = list(s.cells.status)
    done = status.count("completed")
    assert 1 <= done <= 12 and status == ["completed"] * done + ["not_run"] * (24 - done)
