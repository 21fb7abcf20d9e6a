"""The instructor's gradebook: a scripted class written through the real class log, scored and
laid out as Canvas's and Moodle's gradebook imports take it (checked by a validator written from
their documented formats), the raw attempt stream, and bad input refused with exit code 2."""

import csv
import io
import sqlite3

import pytest

from gearlab import classroom, gradebook
from gearlab.cli import main

EX1, EX2 = "mesh-frequency-3000", "rk4-limit"


def _class_log(path) -> str:
    """Five students, two exercises, known attempts (times in order), and one reveal."""
    log = classroom.connect(str(path))
    t = [1_800_000_000.0]

    def say(student, question, answer, correct, slip=""):
        t[0] += 10
        log.record(student, question, answer, correct, at=t[0], variant="v1", slip=slip)

    say("ana", f"exercise:{EX1}", "1650 Hz", True)                                  # right at once
    say("ana", f"exercise:{EX2}", "1e-4", False)
    say("ana", f"exercise:{EX2}", "6.6e-5", True)                                  # right at the 2nd
    for answer in ("1", "2", "3", "4"):
        say("ben", f"exercise:{EX1}", answer, False, slip="a power of 1000")
    say("ben", f"exercise:{EX1}", "1650", True)                                    # right at the 5th
    say("cai", f"exercise:{EX1}", "1", False)
    say("cai", f"exercise:{EX1}", "2", False)
    say("cai", f"exercise:{EX1}", "3", False)
    say("cai", classroom.SOLUTION + EX1, "worked solution shown", None)            # then read the answer
    say("cai", f"exercise:{EX1}", "1650", True)
    say("dee", f"exercise:{EX2}", "=1+1", False)                                   # never right
    say("eve", "prediction:01-pairs-in-contact", "always one", False)              # no exercise at all
    say("ana", f"exercise:{EX1}", "1", False)                                      # wrong after right: still 1
    log.settle(30)
    log.close()
    return str(path)


EXPECTED = {  # default scoring: 1 within 3 attempts, 0.5 after, 0 after a reveal
    "ana": {EX1: 1.0, EX2: 1.0}, "ben": {EX1: 0.5, EX2: 0.0}, "cai": {EX1: 0.0, EX2: 0.0},
    "dee": {EX1: 0.0, EX2: 0.0}, "eve": {EX1: 0.0, EX2: 0.0}}


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    return _class_log(tmp_path_factory.mktemp("gradebook") / "class.sqlite")


def test_the_scripted_class_scores_as_expected(log):
    rows = gradebook.read_log(log)
    columns, table = gradebook.scores(rows)
    assert columns == [EX1, EX2]                                    # the course's order
    assert table == EXPECTED
    # the reveal rule, and the partial credit, are the instructor's
    assert gradebook.scores(rows, gradebook.Scoring(reveal="partial"))[1]["cai"][EX1] == 0.5
    assert gradebook.scores(rows, gradebook.Scoring(reveal="ignore"))[1]["cai"][EX1] == 0.5   # 4th attempt
    assert gradebook.scores(rows, gradebook.Scoring(within=4, reveal="ignore"))[1]["cai"][EX1] == 1.0
    assert gradebook.scores(rows, gradebook.Scoring(within=1, partial=0.25))[1]["ana"][EX2] == 0.25


def _canvas_errors(text: str) -> list[str]:
    """Canvas's gradebook import (Canvas guides, "How do I import grades in the Gradebook?"): a
    UTF-8 CSV whose header starts with Student, ID, SIS User ID, SIS Login ID, Section, then one
    column per assignment (a new name makes a new assignment); an optional "Points Possible" row;
    each student row names the student by one of ID, SIS User ID, SIS Login ID (or the name); a
    score is a number or empty."""
    rows = list(csv.reader(io.StringIO(text)))
    errors = []
    fixed = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
    if rows[0][:5] != fixed:
        return [f"header starts {rows[0][:5]}, not {fixed}"]
    assignments = rows[0][5:]
    if not assignments or len(set(assignments)) != len(assignments) or not all(a.strip() for a in assignments):
        errors.append(f"assignment columns {assignments}: they must be there, named and distinct")
    body = rows[1:]
    if body and body[0][0].strip() == "Points Possible":
        if not all(_is_number(x) and float(x) > 0 for x in body[0][5:]):
            errors.append(f"points possible {body[0][5:]} must be positive numbers")
        body = body[1:]
    for r in body:
        if len(r) != len(rows[0]):
            errors.append(f"row {r} has {len(r)} cells, the header {len(rows[0])}")
        if not any(x.strip() for x in r[:4]):
            errors.append(f"row {r} names no student")
        errors += [f"score {x!r} of {r[0]} is not a number" for x in r[5:] if x and not _is_number(x)]
    return errors


def _moodle_errors(text: str) -> list[str]:
    """Moodle's CSV grade import (Moodle docs, "Import grades"): a header row; one column the
    import maps users by ("Identify user by": user id, username, ID number or email address), its
    values distinct and present in every row; every other column either a name or a grade item
    (mapped to an existing item or a new one) holding numbers or empty cells."""
    rows = list(csv.reader(io.StringIO(text)))
    header = [h.strip().lower() for h in rows[0]]
    identifiers = [i for i, h in enumerate(header) if h in ("username", "id number", "email address", "user id")]
    if not identifiers:
        return [f"no column Moodle can identify users by in {rows[0]}"]
    usable = [i for i in identifiers if all(r[i].strip() for r in rows[1:])
              and len({r[i] for r in rows[1:]}) == len(rows) - 1]
    errors = [] if usable else ["no identifier column is filled and distinct in every row"]
    texts = set(identifiers) | {i for i, h in enumerate(header) if h in ("full name", "first name", "last name")}
    for r in rows[1:]:
        errors += [f"grade {r[i]!r} in {rows[0][i]} is not a number" for i in range(len(r))
                   if i not in texts and r[i] and not _is_number(r[i])]
    return errors


def _is_number(x: str) -> bool:
    try:
        float(x)
        return True
    except ValueError:
        return False


def test_the_canvas_layout_passes_the_canvas_validator_and_holds_the_table(log, tmp_path, capsys):
    out = tmp_path / "canvas.csv"
    assert main(["gradebook", log, "--format", "canvas", "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert _canvas_errors(text) == []
    rows = list(csv.DictReader(io.StringIO(text)))
    assert rows[0]["Student"] == "Points Possible"
    got = {r["SIS Login ID"]: {e: float(r[e]) for e in (EX1, EX2)} for r in rows[1:]}
    assert got == EXPECTED
    # the validator is not a rubber stamp
    assert _canvas_errors(text.replace("SIS Login ID", "Login")) != []
    assert _canvas_errors(text.replace(",0.5", ",half")) != []


def test_the_moodle_layout_with_names_passes_the_moodle_validator(log, tmp_path):
    names = tmp_path / "names.csv"
    names.write_text("student,name,email,username\n"
                     "ana,Ana Lima,ana@uni.example,alima\nben,=HYPERLINK(\"http://x\"),ben@uni.example,bsilva\n"
                     "zoe,Zoe Absent,zoe@uni.example,zabsent\n", encoding="utf-8")
    out = tmp_path / "moodle.csv"
    assert main(["gradebook", log, "--format", "moodle", "--names", str(names), "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    assert _moodle_errors(text) == []
    rows = {r["Username"]: r for r in csv.DictReader(io.StringIO(text))}
    assert rows["alima"]["Email address"] == "ana@uni.example" and float(rows["alima"][EX2]) == 1.0
    assert rows["bsilva"]["Full name"] == "'=HYPERLINK(\"http://x\")"      # a formula is kept as text
    assert float(rows["zabsent"][EX1]) == 0.0                              # in the names, not in the log
    assert float(rows["bsilva"][EX1]) == 0.5
    assert set(rows) == {"alima", "bsilva", "cai", "dee", "eve", "zabsent"}
    assert _moodle_errors(text.replace("Username", "Login").replace("Email address", "Mail")) != []


def test_the_attempt_stream_has_its_documented_columns(log, capsys):
    assert main(["gradebook", log, "--attempts"]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert tuple(rows[0]) == gradebook.ATTEMPT_COLUMNS
    assert len(rows) == 16
    ben = [r for r in rows if r["student"] == "ben"]
    assert [r["verdict"] for r in ben] == ["wrong"] * 4 + ["right"]
    assert ben[0]["slip"] == "a power of 1000" and ben[0]["variant"] == "v1" and ben[0]["kind"] == "exercise"
    assert [r["kind"] for r in rows if r["student"] == "cai"][3] == "solution"
    assert next(r for r in rows if r["student"] == "dee")["answer"] == "'=1+1"
    assert next(r for r in rows if r["student"] == "eve")["verdict"] == "wrong"
    assert rows[0]["time_utc"].startswith("2027-01-15T08:00:10")


def test_bad_input_exits_2_with_a_clear_message(tmp_path, capsys):
    not_a_log = tmp_path / "other.sqlite"
    sqlite3.connect(not_a_log).execute("CREATE TABLE x (a)").connection.commit()
    text_file = tmp_path / "notes.txt"
    text_file.write_text("hello, this is not a database at all" * 50)
    cases = [([str(tmp_path / "missing.sqlite")], "no such file"),
             ([str(not_a_log)], "not a class log"),
             ([str(text_file)], "not a class log"),
             (["mysql://host/db"], "postgresql://"),
             (["postgresql://nobody@127.0.0.1:1/none"], "cannot be read"),
             ([str(not_a_log), "--within", "0"], "within"),
             ([str(not_a_log), "--partial", "2"], "partial"),
             ([str(not_a_log), "--names", str(tmp_path / "no-names.csv")], "names file"),
             ([str(not_a_log), "--names", str(text_file)], "'student' column")]
    for argv, message in cases:
        assert main(["gradebook", *argv]) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("gearlab: error:") and message in err, (argv, err)
    assert not (tmp_path / "missing.sqlite").exists()               # the log is only read


def test_an_unknown_exercise_is_refused(log, capsys):
    assert main(["gradebook", log, "--exercises", "no-such-exercise"]) == 2
    assert "no-such-exercise" in capsys.readouterr().err


def test_the_lesson_widget_logs_its_slips_and_the_reveal_of_the_worked_solution(tmp_path, monkeypatch):
    from gearlab.ui.question import Question
    monkeypatch.setenv(classroom.ENVIRONMENT, str(tmp_path / "class.sqlite"))
    monkeypatch.setenv(classroom.SPOOL_ENVIRONMENT, str(tmp_path / "spool"))
    monkeypatch.setenv("JUPYTERHUB_USER", "ana")
    monkeypatch.setattr(classroom, "_FROM_ENV", {})
    q = Question(EX1)
    for i, answer in enumerate(("1.65", "1234 Hz", "5", "1650 Hz")):     # 1.65: the kHz written as Hz
        q._message(None, {"answer": answer, "attempt": f"a{i}"}, [])
        if i == 2:
            q._message(None, {"reveal": True}, [])
            q._message(None, {"reveal": True}, [])                      # once in the log
    log = classroom.from_environment()
    assert log.settle(30)
    rows = gradebook.read_log(log.url)
    assert [(r.question, r.correct) for r in rows] == [
        (f"exercise:{EX1}", False), (f"exercise:{EX1}", False), (f"exercise:{EX1}", False),
        (classroom.SOLUTION + EX1, None), (f"exercise:{EX1}", True)]
    assert "power of 1000" in rows[0].slip and rows[1].slip == ""
    assert gradebook.scores(rows)[1] == {"ana": {EX1: 0.0}}
    assert set(log.tally()) == {f"exercise:{EX1}"}                     # the reveal is no answer in the view
    log.close()


def test_a_log_made_before_variants_gets_the_new_columns_and_keeps_its_rows(tmp_path):
    path = tmp_path / "old.sqlite"
    db = sqlite3.connect(path)
    db.execute("""CREATE TABLE attempts (id INTEGER PRIMARY KEY AUTOINCREMENT, attempt TEXT NOT NULL UNIQUE,
                  student TEXT NOT NULL, question TEXT NOT NULL, answer TEXT NOT NULL, correct INTEGER,
                  round INTEGER NOT NULL, at DOUBLE PRECISION NOT NULL)""")
    db.execute("INSERT INTO attempts (attempt, student, question, answer, correct, round, at) "
               f"VALUES ('x1', 'ana', 'exercise:{EX1}', '1650', 1, 0, 10.0)")
    db.commit()
    db.close()
    assert gradebook.scores(gradebook.read_log(path))[1] == {"ana": {EX1: 1.0}}    # read as it is
    log = classroom.connect(path)
    log.record("ben", f"exercise:{EX1}", "1.65", False, variant="z=40", slip="a power of 1000")
    assert log.settle(30)
    log.close()
    rows = gradebook.read_log(path)
    assert [(r.student, r.variant, r.slip) for r in rows] == [("ana", "", ""), ("ben", "z=40", "a power of 1000")]


def test_the_gradebook_of_a_postgresql_log_and_one_made_before_variants(tmp_path, capsys):
    import os
    import time

    import psycopg
    from serving import start_postgres
    url, stop = start_postgres()
    try:
        name = f"gb_{os.getpid()}_{time.monotonic_ns()}"
        with psycopg.connect(url, autocommit=True) as db:
            db.execute(f"CREATE DATABASE {name}")
        target = url.rsplit("/", 1)[0] + "/" + name
        with psycopg.connect(target, autocommit=True) as db:       # a log made before variants and slips
            db.execute("""CREATE TABLE attempts (id BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY,
                          attempt TEXT NOT NULL UNIQUE, student TEXT NOT NULL, question TEXT NOT NULL,
                          answer TEXT NOT NULL, correct INTEGER, round INTEGER NOT NULL,
                          at DOUBLE PRECISION NOT NULL)""")
            db.execute("INSERT INTO attempts (attempt, student, question, answer, correct, round, at) "
                       f"VALUES ('x1', 'ana', 'exercise:{EX1}', '1650', 1, 0, 10.0)")
        assert gradebook.scores(gradebook.read_log(target))[1] == {"ana": {EX1: 1.0}}
        log = classroom.connect(target)                            # a kernel of the new gearlab
        log.record("ben", f"exercise:{EX1}", "1.65", False, variant="speed=2500 teeth=33", slip="a power of 1000")
        log.record("ben", f"exercise:{EX1}", "1375", True, variant="speed=2500 teeth=33")
        assert log.settle(30)
        log.close()
        out = tmp_path / "grades.csv"
        assert main(["gradebook", target, "--out", str(out)]) == 0
        assert _canvas_errors(out.read_text()) == []
        got = {r["SIS Login ID"]: float(r[EX1]) for r in list(csv.DictReader(out.open()))[1:]}
        assert got == {"ana": 1.0, "ben": 1.0}
        assert main(["gradebook", target, "--attempts"]) == 0
        rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
        assert [(r["student"], r["variant"], r["slip"]) for r in rows] == [
            ("ana", "", ""), ("ben", "speed=2500 teeth=33", "a power of 1000"), ("ben", "speed=2500 teeth=33", "")]
        assert main(["gradebook", url.rsplit("/", 1)[0] + "/postgres"]) == 2   # a database with no class log
        assert "not a class log" in capsys.readouterr().err
    finally:
        stop()
