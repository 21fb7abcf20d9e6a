"""Sweeps and ensembles on Dask match local processes bit for bit, survive lost workers, resume."""

import dataclasses
import json
import multiprocessing
import os
import pathlib
import signal

import numpy as np
import pytest
from distributed import Client, LocalCluster

from gearlab import Scenario, monte_carlo, presets
from gearlab.cli import main
from gearlab.parallel import run_jobs
from gearlab.sweep import speed_sweep

PAIR = presets.study_pair()
SPEEDS = np.linspace(1500.0, 6000.0, 8)
SC = Scenario(random_error=True, seed=11)


@pytest.fixture(scope="module")
def client():
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def reference():
    return speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, workers=1)


def test_sweep_on_dask_is_identical_to_local(client, reference):
    d = speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, scheduler=client)
    assert np.array_equal(d.rms_dte, reference.rms_dte)
    assert np.array_equal(d.acceleration_std, reference.acceleration_std)


def test_monte_carlo_on_dask_is_identical_to_local(client):
    scen = [Scenario(), Scenario(random_error=True)]
    a = monte_carlo(PAIR, presets.study_operating(), scen, n=6, duration=0.02, workers=1)
    b = monte_carlo(PAIR, presets.study_operating(), scen, n=6, duration=0.02, scheduler=client)
    assert np.array_equal(a.samples, b.samples)


def test_a_killed_local_worker_loses_nothing(reference):
    killed = []
    others = {p.pid for p in multiprocessing.active_children()}   # e.g. the Dask cluster's workers

    def kill_one(done, total):
        if done == 1 and not killed:                              # one of the sweep's pool workers
            child = next(p for p in multiprocessing.active_children()   # (a Dask worker its nanny
                         if p.pid not in others and not p.name.startswith("Dask"))   # restarts is not)
            os.kill(child.pid, signal.SIGKILL)
            killed.append(child.pid)

    with pytest.warns(RuntimeWarning, match="worker process died"):
        s = speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, workers=2, progress=kill_one)
    assert killed and np.array_equal(s.rms_dte, reference.rms_dte)


def test_a_killed_dask_worker_loses_nothing(client, reference):
    pids = list(client.run(os.getpid).values())
    killed = []

    def kill_one(done, total):
        if done == 1 and not killed:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])

    s = speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, scheduler=client, progress=kill_one)
    assert killed and np.array_equal(s.rms_dte, reference.rms_dte)


def test_an_interrupted_sweep_resumes_from_its_checkpoint(tmp_path, reference):
    path = tmp_path / "sweep.jsonl"

    def stop_after_three(done, total):
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, workers=1, progress=stop_after_three, checkpoint=path)
    with open(path, "a") as fh:
        fh.write('{"index": 7, "speed_')                     # a line cut short by the interruption
    assert len([json.loads(x) for x in path.read_text().splitlines()[:3]]) == 3
    ran = []
    s = speed_sweep(PAIR, 2340.7, SPEEDS, SC, duration=0.02, workers=1,
                    progress=lambda done, total: ran.append(done), checkpoint=path)
    assert ran == [4, 5, 6, 7, 8]                           # only the unfinished five ran
    assert np.array_equal(s.rms_dte, reference.rms_dte)


def test_cli_ensemble_on_the_embedded_cluster(capsys):
    assert main(["sweep", "--monte-carlo", "4", "--random-error", "--duration", "0.02",
                 "--scheduler", "local", "--workers", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    est = out["acceleration_std"]["pinion_y"]
    assert out["n"] == 4 and est["low"] < est["mean"] < est["high"]


def test_the_embedded_clusters_workers_keep_glibcs_adaptive_mmap_threshold(monkeypatch):
    """Dask's default MALLOC_TRIM_THRESHOLD_ makes every array of a realisation a fresh mapping
    (20-25 % slower): the embedded cluster's workers start without it, with Dask's other settings.
    (A Dask cluster started before in this process, as this module's, left it in os.environ.)"""
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    got = dict(run_jobs(os.getenv, ["MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS"], workers=1, scheduler="local"))
    assert got == {0: None, 1: "1"}


def test_a_checkpoint_from_another_sweep_is_refused_and_a_cut_line_swallows_nothing(tmp_path, reference):
    """Found by the attack on the served pages: a checkpoint reused with another torque (or
    random error) once returned the old results silently."""
    path = tmp_path / "sweep.jsonl"
    speed_sweep(PAIR, 2340.7, SPEEDS[:2], SC, duration=0.02, workers=1, checkpoint=path)
    with pytest.raises(ValueError, match="was written for another sweep"):
        speed_sweep(PAIR, 1000.0, SPEEDS[:2], SC, duration=0.02, workers=1, checkpoint=path)
    with pytest.raises(ValueError, match="was written for another sweep"):
        speed_sweep(PAIR, 2340.7, SPEEDS[:2], dataclasses.replace(SC, random_error=not SC.random_error),
                    duration=0.02, workers=1, checkpoint=path)
    # an interruption cut the last record short: the next run's records still land whole
    cut = tmp_path / "cut.jsonl"
    speed_sweep(PAIR, 2340.7, SPEEDS[:3], SC, duration=0.02, workers=1, checkpoint=cut)
    text = cut.read_text()
    cut.write_text(text[: len(text) - 25])                 # the last record loses its end
    again = speed_sweep(PAIR, 2340.7, SPEEDS[:3], SC, duration=0.02, workers=1, checkpoint=cut)
    assert np.array_equal(again.rms_dte, reference.rms_dte[:3])
    assert all(line.startswith("{") for line in cut.read_text().splitlines())
    rows = [json.loads(line) for line in cut.read_text().splitlines()[1:] if line.endswith("}")]
    assert sorted(r["index"] for r in rows if "index" in r)[-1] == 2


@pytest.mark.parametrize("threaded", [False, True], ids=["script", "threaded"])
def test_pool_workers_end_when_their_parent_is_killed(tmp_path, threaded):
    """A killed parent (SIGKILL: no chance to shut its pool down) must not leave its workers
    running with their memory (the attack on the served dashboards found them lingering), whether
    it forked them itself (a script) or its forkserver did (a process with threads)."""
    import subprocess
    import sys
    import time

    import psutil
    script = tmp_path / "parent.py"
    script.write_text("import threading, time, gearlab\nif __name__ == '__main__':\n"
                      + ("    threading.Thread(target=time.sleep, args=(600,), daemon=True).start()\n" if threaded else "")
                      + "    gearlab.monte_carlo(gearlab.presets.study_pair(), gearlab.presets.study_operating(),\n"
                      "                        gearlab.Scenario(random_error=True), n=400, duration=1.0, workers=2)\n")
    parent = subprocess.Popen([sys.executable, str(script)])

    def workers():
        found = []
        for p in psutil.Process(parent.pid).children(recursive=True):
            try:
                line = " ".join(p.cmdline())
            except psutil.Error:
                continue
            if "resource_tracker" not in line and not (p.ppid() == parent.pid and "forkserver" in line):
                found.append(p)
        return found
    try:
        deadline = time.monotonic() + 120
        while len(workers()) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(workers()) == 2
        forked_by = {p.ppid() for p in workers()}
        assert (forked_by == {parent.pid}) != threaded, forked_by        # a forkserver's with threads
        everything = psutil.Process(parent.pid).children(recursive=True)   # the forkserver's too
        time.sleep(1.0)                                    # working
    finally:
        parent.send_signal(signal.SIGKILL)
        parent.wait()
    gone, alive = psutil.wait_procs(everything, timeout=10)
    assert not alive, [p.pid for p in alive]


def test_a_process_with_threads_forks_its_workers_from_a_forkserver_not_from_itself(monkeypatch):
    """A fork of a process with threads (a Jupyter kernel's, Dask's) can inherit a lock one of them
    held, and hang: with a thread running, the workers' parent is the pool's forkserver, not this
    process; with none (a script) the pool forks them itself, so its workers need not import the
    script again."""
    import threading
    from gearlab import parallel
    held = threading.Event()
    thread = threading.Thread(target=held.wait, daemon=True)
    thread.start()
    try:
        stat = pathlib.Path("/proc/self/stat")
        lines = dict(run_jobs(pathlib.Path.read_text, [stat, stat], workers=2))
    finally:
        held.set()
        thread.join()
    parents = {int(line.rsplit(")", 1)[1].split()[1]) for line in lines.values()}
    assert os.getpid() not in parents and len(parents) == 1
    monkeypatch.setattr(threading, "active_count", lambda: 1)
    assert parallel._context().get_start_method() == "fork"
    monkeypatch.setattr(threading, "active_count", lambda: 2)
    assert parallel._context().get_start_method() in ("forkserver", "spawn")
