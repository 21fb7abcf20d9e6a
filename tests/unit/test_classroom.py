"""The class log: what the instructor's live view reads, on SQLite and on a real PostgreSQL server;
many students at once, a second vote, the export, and a kernel killed mid-write."""

import csv
import io
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from gearlab import classroom
from serving import start_postgres


@pytest.fixture(scope="module")
def postgres():
    url, stop = start_postgres()
    yield url
    stop()


@pytest.fixture(params=["sqlite", "postgresql"])
def url(request, tmp_path):
    """A fresh class log of each kind."""
    if request.param == "sqlite":
        return str(tmp_path / "class.sqlite")
    base = request.getfixturevalue("postgres")
    import psycopg
    name = f"class_{os.getpid()}_{time.monotonic_ns()}"
    with psycopg.connect(base, autocommit=True) as db:
        db.execute(f"CREATE DATABASE {name}")
    return base.rsplit("/", 1)[0] + "/" + name


def test_a_tally_counts_each_students_latest_answer_and_who_got_it_right(url):
    log = classroom.connect(url)
    log.record("ana", "exercise:e1", "12 Hz", False, attempt="1")
    log.record("ana", "exercise:e1", "1.65 kHz", True, attempt="2")
    log.record("ben", "exercise:e1", "12 Hz", False, attempt="3")
    log.record("ana", "prediction:p1", "it doubles", True, attempt="4")
    log.record("ben", "prediction:p1", "it doubles", True, attempt="5")
    log.record("ben", "prediction:p1", "it halves", False, attempt="6")     # changed their mind
    assert log.settle(30)
    t = log.tally()
    assert t["exercise:e1"].students == 2 and t["exercise:e1"].right == 1
    assert t["exercise:e1"].answers == {"1.65 kHz": 1, "12 Hz": 1}
    assert t["prediction:p1"].answers == {"it doubles": 1, "it halves": 1}
    assert t["prediction:p1"].right == 1 and t["prediction:p1"].share_right == 0.5


def test_an_attempt_sent_again_is_kept_once(url):
    log = classroom.connect(url)
    for _ in range(3):
        log.record("ana", "exercise:e1", "1.65 kHz", True, attempt="same")
    assert log.settle(30)
    out = io.StringIO()
    assert log.export_csv(out) == 1


def test_a_second_vote_starts_from_nothing_and_the_first_stays_in_the_export(url, tmp_path):
    log = classroom.connect(url)
    log.record("ana", "prediction:p1", "it doubles", True, attempt="a")
    assert log.settle(30)
    assert log.reset("prediction:p1") == 1
    assert log.tally()["prediction:p1"] == classroom.Tally("prediction:p1", 1)
    log.record("ana", "prediction:p1", "it halves", False, attempt="b")
    assert log.settle(30)
    t = log.tally()["prediction:p1"]
    assert t.round == 1 and t.answers == {"it halves": 1}
    assert log.reset("prediction:p1") == 2
    path = tmp_path / "class.csv"
    assert log.export_csv(path) == 2
    rows = list(csv.DictReader(path.open()))
    assert [(r["student"], r["round"], r["answer"], r["correct"]) for r in rows] == [
        ("ana", "0", "it doubles", "True"), ("ana", "1", "it halves", "False")]
    assert rows[0]["time_utc"].endswith("+00:00")


# A student's kernel writing: gearlab.classroom itself, loaded from its file (it needs nothing of
# the rest of gearlab), so twenty of them start in a second instead of importing the whole stack.
WRITER = textwrap.dedent("""
    import importlib.util, sys
    spec = importlib.util.spec_from_file_location("classroom", sys.argv[4])
    classroom = sys.modules["classroom"] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(classroom)
    url, student, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    log = classroom.connect(url)
    print("ready", flush=True)
    sys.stdin.readline()
    for i in range(n):
        log.record(student, "prediction:p1", "it doubles" if i % 3 else "it halves", i % 3 != 0,
                   attempt=f"{student}-p-{i}")
        log.record(student, "exercise:e1", "1.65 kHz", True, attempt=f"{student}-e-{i}")
    log.close(None)
    print("done", flush=True)
""")


def _writers(url, students, n):
    """One process per student (as each has a kernel), all started together once connected."""
    procs = [subprocess.Popen([sys.executable, "-c", WRITER, url, s, str(n), classroom.__file__], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True) for s in students]
    assert all(p.stdout.readline().strip() == "ready" for p in procs)
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    return procs


def test_twenty_students_answering_at_once_are_all_counted(url):
    classroom.connect(url).close()                       # the schema, as the first kernel makes it
    students = [f"s{i:02d}" for i in range(20)]
    procs = _writers(url, students, n=10)
    assert all(p.wait(120) == 0 and "done" in p.stdout.read() for p in procs)
    log = classroom.connect(url)
    t = log.tally()
    assert t["prediction:p1"].students == 20 and t["exercise:e1"].right == 20
    # each student's last prediction (i = 9) was "it halves", which the model does not give
    assert t["prediction:p1"].answers == {"it halves": 20} and t["prediction:p1"].right == 0
    assert log.export_csv(io.StringIO()) == 20 * 10 * 2


def test_a_kernel_killed_mid_write_loses_and_duplicates_nothing_once_the_page_replays(url):
    """The page keeps every attempt with its id and replays them to the next kernel: whatever the
    killed one had written is there once, the rest is written by the replay."""
    classroom.connect(url).close()
    n = 1500
    (proc,) = _writers(url, ["victim"], n=n)
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.wait(10)
    log = classroom.connect(url)
    written = log.export_csv(io.StringIO())
    assert 0 < written < 2 * n, "the kill should land mid-run"
    for i in range(n):                                   # the replay, as the new kernel gets it
        log.record("victim", "prediction:p1", "it doubles" if i % 3 else "it halves", i % 3 != 0,
                   attempt=f"victim-p-{i}")
        log.record("victim", "exercise:e1", "1.65 kHz", True, attempt=f"victim-e-{i}")
    assert log.settle(60)
    out = io.StringIO()
    assert log.export_csv(out) == 2 * n
    ids = [r["attempt"] for r in csv.DictReader(io.StringIO(out.getvalue()))]
    assert len(set(ids)) == 2 * n


def test_bad_logs_are_refused_with_the_reason(tmp_path):
    with pytest.raises(ValueError, match="only a SQLite path"):
        classroom.connect("mysql://x/y")
    with pytest.raises(ValueError, match="does not exist"):
        classroom.connect(tmp_path / "nowhere" / "class.sqlite")
    with pytest.raises(TypeError, match="url must be"):
        classroom.connect(42)
    log = classroom.connect(tmp_path / "c.sqlite")
    with pytest.raises(TypeError, match="answer must be a str"):
        log.record("ana", "exercise:e1", 3.0, True)


def test_the_lesson_widgets_write_to_the_servers_log_and_show_the_student_nothing_of_it(tmp_path, monkeypatch):
    from gearlab.ui.question import Question
    monkeypatch.setenv(classroom.ENVIRONMENT, str(tmp_path / "class.sqlite"))
    monkeypatch.setenv(classroom.SPOOL_ENVIRONMENT, str(tmp_path / "spool"))
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    monkeypatch.setattr(classroom, "_FROM_ENV", {})
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])           # the other student's kernel
    other = Question("contact-ratio-unity")
    other._message(None, {"answer": "1.61", "attempt": "x1"}, [])
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])           # mine
    mine = Question("contact-ratio-unity")
    mine._message(None, {"answer": "2", "attempt": "m1"}, [])
    again = Question("contact-ratio-unity")                     # the same page replays into a new widget
    again._message(None, {"restore": [{"answer": "2", "attempt": "m1"}]}, [])
    Question("contact-ratio-unity")._message(None, {"restore": ["2"]}, [])    # an old page's replay: not logged
    log = classroom.from_environment()
    assert log.settle(30)
    t = log.tally()["exercise:contact-ratio-unity"]
    assert t.students == 2 and t.answers == {"1.61": 1, "2": 1}
    synced = " ".join(str(getattr(mine, n)) for n in mine.trait_names(sync=True))
    assert "1.61" not in synced
    log.close()


def test_the_instructors_view_follows_the_log_and_says_when_there_is_none(tmp_path, monkeypatch):
    from gearlab.ui.classview import ClassView
    monkeypatch.delenv(classroom.ENVIRONMENT, raising=False)
    assert "GEARLAB_CLASS_LOG is not set" in ClassView().children[0].value
    log = classroom.connect(tmp_path / "c.sqlite")
    view = ClassView(log, interval=0.05)
    try:
        assert "No answers yet" in view.heading.value
        log.record("ana", "exercise:contact-ratio-unity", "1.61", True, attempt="1")
        assert log.settle(30)
        deadline = time.monotonic() + 10
        while "1</b> student answered" not in view.heading.value and time.monotonic() < deadline:
            time.sleep(0.05)
        assert "100 %</b> right" in view.heading.value and "1.61" in view.bars.value
        view.reset.click()
        assert "No answers yet in this round" in view.bars.value
    finally:
        view.close()
