"""Every export is written atomically: a failure part-way through leaves the file that was
there untouched and no partial file behind (the brief: nothing already saved is lost)."""

import os

import numpy as np
import pytest

from gearlab import io as gio
from gearlab import presets, save_stiffness_csv, simulate
from gearlab.acoustics import radiator_estimate, save_transfer_functions
from gearlab.cli import main as cli
from gearlab.config import RunConfig, save_config
from gearlab.report import save_report

PAIR, OP = presets.unity_pair(), presets.unity_operating()


@pytest.fixture(scope="module")
def response():
    return simulate(PAIR, OP, duration=0.005)


def exporters(response):
    return {
        "npz": (lambda p: response.save(p), ".npz"),
        "config": (lambda p: save_config(p, RunConfig(PAIR, OP, response.scenario)), ".toml"),
        "report": (lambda p: save_report(response, p), ".html"),
        "stiffness": (lambda p: save_stiffness_csv(p, PAIR, 50), ".csv"),
        "transfer": (lambda p: save_transfer_functions(p, radiator_estimate()), ".csv"),
        "cli csv": (lambda p: cli(["simulate", "--preset", "unity", "--duration", "0.005", "--out", str(p)]), ".csv"),
    }


@pytest.mark.parametrize("name", ["npz", "config", "report", "stiffness", "transfer", "cli csv"])
def test_an_interrupted_export_keeps_the_old_file_and_leaves_no_partial_one(name, response, tmp_path,
                                                                             monkeypatch):
    export, suffix = exporters(response)[name]
    target = tmp_path / f"out{suffix}"
    target.write_bytes(b"the good file saved earlier")
    real_replace = os.replace

    def interrupted(src, dst):                 # the process dies between writing and renaming
        raise KeyboardInterrupt
    monkeypatch.setattr(gio.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        export(target)
    monkeypatch.setattr(gio.os, "replace", real_replace)
    assert target.read_bytes() == b"the good file saved earlier"
    assert [p.name for p in tmp_path.iterdir()] == [target.name]
    export(target)                             # and without the interruption it is written
    assert target.read_bytes() != b"the good file saved earlier" and target.stat().st_size > 0


def test_a_failure_while_writing_keeps_the_old_npz(response, tmp_path, monkeypatch):
    target = tmp_path / "r.npz"
    response.save(target)
    before = target.read_bytes()
    monkeypatch.setattr(gio.np, "savez_compressed", lambda fh, **kw: (fh.write(b"half"), 1 / 0))
    with pytest.raises(ZeroDivisionError):
        response.save(target)
    assert target.read_bytes() == before and len(list(tmp_path.iterdir())) == 1
    assert np.array_equal(gio.load_response(target).t, response.t)


@pytest.mark.parametrize("name", ["npz", "config", "report", "stiffness", "transfer", "cli csv"])
def test_an_export_honours_the_umask_and_keeps_an_existing_files_mode(name, response, tmp_path):
    export, suffix = exporters(response)[name]
    old = os.umask(0o022)
    try:
        export(tmp_path / f"new{suffix}")
        assert oct((tmp_path / f"new{suffix}").stat().st_mode & 0o777) == oct(0o644)
        os.umask(0o077)
        export(tmp_path / f"private{suffix}")
        assert oct((tmp_path / f"private{suffix}").stat().st_mode & 0o777) == oct(0o600)
        shared = tmp_path / f"shared{suffix}"
        shared.write_bytes(b"")
        shared.chmod(0o664)
        export(shared)                          # an instructor's file keeps the mode it had
        assert oct(shared.stat().st_mode & 0o777) == oct(0o664)
    finally:
        os.umask(old)


def test_an_export_is_synced_to_disk_before_it_replaces_the_old_file(response, tmp_path, monkeypatch):
    events = []
    real_fsync, real_replace = os.fsync, os.replace
    monkeypatch.setattr(gio.os, "fsync", lambda fd: (events.append("fsync"), real_fsync(fd))[1])
    monkeypatch.setattr(gio.os, "replace", lambda a, b: (events.append("replace"), real_replace(a, b))[1])
    response.save(tmp_path / "r.npz")
    assert events == ["fsync", "replace", "fsync"]           # the file, the rename, the directory
