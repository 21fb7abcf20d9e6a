"""The class log: what the instructor's live view reads, on SQLite and on a real PostgreSQL server;
many students at once, a second vote, the export, and a kernel killed mid-write."""

import csv
import errno
import io
import json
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
        log.flush()                                      # a page answers one at a time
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
        assert _until(lambda: "No answers yet" in view.heading.value), view.heading.value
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


def test_cells_a_spreadsheet_would_evaluate_are_exported_as_text(tmp_path):
    log = classroom.connect(tmp_path / "c.sqlite")
    answers = ['=HYPERLINK("http://evil.example","click")', "@SUM(A1:A9)", "+1+2", "-1+cmd|' /C calc'!A0",
               "\t=1+1", "＝1+1", "-3", "-2.5e3", "+12", "1.65 kHz", "−3 dB"]
    for i, answer in enumerate(answers):
        log.record("ana", "exercise:e1", answer, False, attempt=f"a{i}", at=1000.0 + i)
    log.record("=cmd", "exercise:e1", "1", False, attempt="-1+1", at=2000.0)
    assert log.settle(30)
    out = io.StringIO()
    log.export_csv(out)
    rows = list(csv.DictReader(io.StringIO(out.getvalue())))
    assert [r["answer"] for r in rows[:-1]] == [
        "'" + answers[0], "'@SUM(A1:A9)", "'+1+2", "'-1+cmd|' /C calc'!A0", "'=1+1", "'＝1+1",
        "-3", "-2.5e3", "+12", "1.65 kHz", "−3 dB"]                  # plain numbers stay numbers
    assert classroom._cell("\tx") == "'\tx" and classroom._cell("\r=1") == "'\r=1"   # kept by an older log
    assert (rows[-1]["student"], rows[-1]["attempt"], rows[-1]["round"]) == ("'=cmd", "'-1+1", "0")


def test_the_follower_reads_only_the_new_rows_by_the_primary_key(url):
    log = classroom.connect(url)
    students = [f"s{i:03d}" for i in range(200)]
    for i in range(2000):
        log.record(students[i % 200], f"exercise:e{i % 5}", str(i), i % 7 == 0, attempt=f"a{i}", at=1000.0 + i)
    assert log.settle(60)
    follower = classroom.Follower(log)
    assert follower.update() == {f"exercise:e{k}" for k in range(5)} and follower.read == 2000
    assert follower.update() == set() and follower.read == 0
    log.record("s000", "exercise:e0", "late", True, attempt="b1", at=5000.0)
    log.record("s005", "exercise:e0", "replayed late", False, attempt="b2", at=10.0)   # older than s005's latest
    assert log.settle(30)
    assert follower.update() == {"exercise:e0"} and follower.read == 2
    assert follower.tallies() == log.tally()                    # the same as reading it all again
    t = follower.tallies()["exercise:e0"]
    assert t.students == 40 and t.answers["late"] == 1 and "replayed late" not in t.answers
    log.reset("exercise:e0")
    assert follower.update() == {"exercise:e0"} and follower.tallies()["exercise:e0"].students == 0

    # the query uses the index: the primary key, not a scan of the table
    query = classroom._SINCE
    if url.startswith("postgresql"):
        log._execute("ANALYZE attempts")
        plan = " ".join(r[0] for r in log._execute("EXPLAIN " + query, (follower.last - 5, classroom.BATCH)))
        assert "Index Scan using attempts_pkey" in plan and "Seq Scan" not in plan, plan
    else:
        plan = " ".join(r[-1] for r in log._execute("EXPLAIN QUERY PLAN " + query, (follower.last - 5, classroom.BATCH)))
        assert "SEARCH attempts USING INTEGER PRIMARY KEY (rowid>?)" in plan and "SCAN" not in plan, plan


def test_a_log_made_before_rows_had_ids_is_carried_over(tmp_path):
    import sqlite3
    path = tmp_path / "old.sqlite"
    db = sqlite3.connect(path)
    db.execute("""CREATE TABLE attempts (attempt TEXT PRIMARY KEY, student TEXT NOT NULL, question TEXT NOT NULL,
                  answer TEXT NOT NULL, correct INTEGER, round INTEGER NOT NULL, at DOUBLE PRECISION NOT NULL)""")
    db.execute("CREATE INDEX attempts_question ON attempts (question, round)")
    db.executemany("INSERT INTO attempts VALUES (?, ?, ?, ?, ?, 0, ?)",
                   [("x2", "ben", "exercise:e1", "2", 0, 20.0), ("x1", "ana", "exercise:e1", "1.6", 1, 10.0)])
    db.commit()
    db.close()
    log = classroom.connect(path)
    assert log.tally()["exercise:e1"] == classroom.Tally("exercise:e1", 0, {"1.6": 1, "2": 1}, 2, 1, median_attempts=1)
    assert [r[0] for r in log._execute("SELECT attempt FROM attempts ORDER BY id")] == ["x1", "x2"]
    log.record("ana", "exercise:e1", "1.61", True, attempt="x3")
    assert log.settle(30) and log.export_csv(io.StringIO()) == 3


# --- nothing lost: each fault with the real thing ---------------------------------------------------

def _exported(log) -> list[str]:
    out = io.StringIO()
    log.export_csv(out)
    return [r["attempt"] for r in csv.DictReader(io.StringIO(out.getvalue()))]


def _until(condition, timeout=60.0):
    """Wait for ``condition()`` (a generous bound: the machine may be loaded), return whether it held."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


@pytest.fixture
def spool(tmp_path, caplog):
    caplog.set_level("WARNING", logger="gearlab.classroom")
    folder = tmp_path / "spool"
    return folder


def _spooled_and_replayed(log, caplog, fix, attempts):
    """The answers ``attempts`` were spooled with a warning in the server's log; after ``fix()`` they
    are written, the spool is empty and the instructor has a notice."""
    assert _until(lambda: log.waiting()[0] >= len(attempts)), log.waiting()
    assert "refused a write" in caplog.text and log.problem
    assert os.path.exists(log.spool_file)
    fix()
    assert log.settle(90), (log.waiting(), log.problem)
    assert set(attempts) <= set(_exported(log))
    assert not os.path.exists(log.spool_file) and log.waiting() == (0, None)
    assert "are written now" in caplog.text
    assert any("could not write to the class log" in m for _, _, m in log.problems())


def test_a_restarted_or_stopped_postgresql_loses_no_answer(postgres, spool, caplog):
    import psycopg
    with psycopg.connect(postgres, autocommit=True) as db:
        data = db.execute("SHOW data_directory").fetchone()[0]
        db.execute("CREATE DATABASE restarts")
    url = postgres.rsplit("/", 1)[0] + "/restarts"
    as_user = ["runuser", "-u", "postgres", "--"] if os.geteuid() == 0 else []
    pg_ctl = sorted(__import__("glob").glob("/usr/lib/postgresql/*/bin/pg_ctl"))[-1]

    def server(action, *mode):
        # the server's output to its log file: a pipe it kept open would hold this call
        subprocess.run([*as_user, pg_ctl, "-D", data, "-l", os.path.join(os.path.dirname(data), "postgres.log"),
                        "-w", *mode, action], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       timeout=120)

    log = classroom.ClassLog(url, spool=spool, retry=0.2)
    log.record("ana", "exercise:e1", "1", False, attempt="before")
    assert log.settle(30)
    server("restart", "-m", "fast")
    log.record("ana", "exercise:e1", "2", False, attempt="after-restart")     # a dead connection: a new one
    assert log.settle(30) and "refused a write" not in caplog.text
    server("stop", "-m", "fast")
    try:
        for i in range(3):
            log.record("ana", "exercise:e1", "3", False, attempt=f"down-{i}")
        _spooled_and_replayed(log, caplog, lambda: server("restart"), [f"down-{i}" for i in range(3)])
    except BaseException:
        server("restart")                                                   # for the other tests
        raise
    assert {"before", "after-restart"} <= set(_exported(log))
    log.close()


LOCKER = textwrap.dedent("""
    import sqlite3, sys
    db = sqlite3.connect(sys.argv[1], isolation_level=None)
    db.execute("BEGIN EXCLUSIVE")
    print("locked", flush=True)
    sys.stdin.readline()
    db.execute("COMMIT")
""")


def test_a_sqlite_log_locked_by_another_program_neither_blocks_the_feedback_nor_loses_the_answer(
        tmp_path, spool, caplog, monkeypatch):
    from gearlab.ui.classview import ClassView
    from gearlab.ui.question import Question
    path = tmp_path / "class.sqlite"
    classroom.connect(path).close()
    monkeypatch.setenv(classroom.ENVIRONMENT, str(path))
    monkeypatch.setenv(classroom.SPOOL_ENVIRONMENT, str(spool))
    monkeypatch.setattr(classroom, "_FROM_ENV", {})
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])
    locker = subprocess.Popen([sys.executable, "-c", LOCKER, str(path)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    view = None
    try:
        assert locker.stdout.readline().strip() == "locked"
        q = Question("contact-ratio-unity")
        q._message(None, {"answer": "1.61", "attempt": "p1"}, [])
        log = classroom.from_environment()
        assert q.state == "wrong" and "✘" in q.feedback and not log.flush(timeout=0)   # the verdict came before the write
        student = classroom.identify()[0]
        view = ClassView(classroom.ClassLog(path, spool=spool), interval=0.05)
        assert _until(lambda: "1 answer wait" in view.warning.value), view.warning.value
        assert "database is locked" in view.warning.value
        _spooled_and_replayed(log, caplog, lambda: locker.communicate("go\n", timeout=30), [f"{student}/p1"])
        assert _until(lambda: "1</b> student answered" in view.heading.value)
        assert _until(lambda: "are written now" in view.warning.value), view.warning.value
    finally:
        if view:
            view.close()
        locker.kill()
        classroom.from_environment().close()


@pytest.fixture
def small_disk(tmp_path):
    """A tmpfs of 512 kB of its own, unmounted at the end."""
    folder = tmp_path / "disk"
    folder.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=512k,mode=0777", "tmpfs", str(folder)],
                          capture_output=True, text=True)
    if done.returncode:
        pytest.skip(f"a tmpfs cannot be mounted here ({done.stderr.strip()}): needs root or CAP_SYS_ADMIN")
    yield folder
    subprocess.run(["umount", "-l", str(folder)], capture_output=True)


def test_a_full_disk_loses_no_answer(small_disk, spool, caplog):
    log = classroom.ClassLog(small_disk / "class.sqlite", spool=spool, retry=0.2).check()
    filler = small_disk / "filler"
    with open(filler, "wb", buffering=0) as fh:
        try:
            while True:
                fh.write(b"\0" * 4096)
        except OSError as exc:
            assert exc.errno == errno.ENOSPC
    attempts = [f"full-{i}" for i in range(40)]
    for a in attempts:
        log.record("ana", "exercise:e1", "x" * 150, False, attempt=a)
    _spooled_and_replayed(log, caplog, filler.unlink, attempts)
    log.close()


def test_a_read_only_folder_loses_no_answer(small_disk, spool, caplog):
    path = small_disk / "class.sqlite"
    classroom.connect(path).close()
    subprocess.run(["mount", "-o", "remount,ro", str(small_disk)], check=True)
    with pytest.raises(OSError):
        (small_disk / "probe").write_text("x")                    # read-only even to root
    log = classroom.ClassLog(path, spool=spool, retry=0.2)
    log.record("ana", "exercise:e1", "1.61", True, attempt="ro-1")
    log.record("ben", "exercise:e1", "2", False, attempt="ro-2")
    _spooled_and_replayed(log, caplog, lambda: subprocess.run(["mount", "-o", "remount,rw", str(small_disk)], check=True),
                          ["ro-1", "ro-2"])
    log.close()


def test_a_folder_deleted_mid_class_loses_no_later_answer(tmp_path, spool, caplog):
    import shutil
    folder = tmp_path / "class"
    folder.mkdir()
    log = classroom.ClassLog(folder / "class.sqlite", spool=spool, retry=0.2)
    log.record("ana", "exercise:e1", "1", False, attempt="first")
    assert log.settle(30)
    shutil.rmtree(folder)
    log.record("ana", "exercise:e1", "1.61", True, attempt="gone-1")
    log.record("ben", "exercise:e1", "1.61", True, attempt="gone-2")
    _spooled_and_replayed(log, caplog, folder.mkdir, ["gone-1", "gone-2"])
    assert "does not exist" in caplog.text or "deleted" in caplog.text
    log.close()


def test_a_spool_left_by_a_kernel_that_ended_is_written_by_the_next(tmp_path, spool, caplog):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    path = tmp_path / "class.sqlite"
    prefix = os.path.basename(classroom.ClassLog(path, spool=spool).spool_file).split("-")[0]
    spool.mkdir()
    orphan = spool / f"{prefix}-{dead.pid}-abcd.jsonl"
    lines = [json.dumps({"attempt": f"o{i}", "student": "ana", "question": "exercise:e1", "answer": "1",
                         "correct": False, "at": 10.0 + i, "error": "database is locked"}) for i in range(3)]
    orphan.write_text("\n".join(lines) + "\n" + lines[0][:20])          # the last line cut short by the kill
    log = classroom.ClassLog(path, spool=spool, retry=0.2)
    assert log.waiting()[0] == 3
    log.record("ben", "exercise:e1", "2", False, attempt="b1")
    assert log.settle(60)
    assert set(_exported(log)) == {"o0", "o1", "o2", "b1"} and not orphan.exists()
    assert "cannot be read" in caplog.text
    log.close()


def test_the_logs_warnings_go_to_the_servers_log_not_the_page(tmp_path, monkeypatch, capfd):
    """In a kernel sys.stderr is the page; the process's own stderr (fd 2) is the server's log."""
    page = io.StringIO()
    monkeypatch.setattr(sys, "stderr", page)
    folder = tmp_path / "gone"
    log = classroom.ClassLog(folder / "class.sqlite", spool=tmp_path / "spool", retry=0.2)
    log.record("ana", "exercise:e1", "1", False, attempt="a1")
    assert _until(lambda: log.waiting()[0] == 1)
    assert page.getvalue() == ""
    assert "refused a write" in capfd.readouterr().err
    folder.mkdir()
    assert log.settle(60)
    log.close()
