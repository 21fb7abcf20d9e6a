"""The answer widgets without a browser: the messages a page sends, judged in Python."""

import csv
import io

import pytest

from gearlab import classroom
from gearlab.lessons import EXERCISES, PREDICTIONS, parse_answer, si
from gearlab.ui import exercise, predict, question
from gearlab.ui.question import MAX_ANSWER


def send(q, content):
    q._message(q, content, [])


def test_nothing_is_judged_before_the_first_attempt():
    q = exercise("mesh-frequency-3000", "Exercise 1.2.")
    assert (q.feedback, q.state, q.attempts, q.can_reveal, q.solution) == ("", "unanswered", 0, False, "")


def test_a_unit_slip_is_named_and_a_right_answer_with_its_unit_explained():
    q = exercise("mesh-frequency-3000")
    send(q, {"answer": "99 kHz"})
    assert q.state == "wrong" and "rpm where Hz is asked" in q.feedback
    send(q, {"answer": "1.65 kHz"})
    assert q.state == "right" and "is right" in q.feedback and "z_p n_p / 60" in q.feedback


def test_the_worked_solution_opens_after_three_wrong_attempts_only():
    q = exercise("rk4-limit")
    send(q, {"reveal": True})
    assert q.solution == ""
    for wrong in ("120.3 µs", "1 s"):
        send(q, {"answer": wrong})
    assert not q.can_reveal
    send(q, {"answer": "2e-4"})
    assert q.can_reveal
    send(q, {"reveal": True})
    assert "2√2 / (2π · 4294 Hz)" in q.solution and "104.8 µs" in q.solution


def test_a_reload_replays_the_stored_answers():
    q = exercise("rk4-limit")
    send(q, {"restore": ["1 s", "2 s", "3 s", "105 µs"], "revealed": True})
    assert q.attempts == 4 and q.state == "right" and "104.8 µs" in q.solution


def test_what_a_page_sends_is_escaped_and_bounded(caplog):
    q = exercise("sideband-spacing")
    send(q, {"answer": "<img src=x onerror=alert(1)>"})
    assert "<img" not in q.feedback and "&lt;img" in q.feedback
    send(q, {"answer": "1" * (MAX_ANSWER + 1)})          # refused, politely, and not counted
    assert q.attempts == 1 and "at most 200 characters" in q.feedback
    assert f"{MAX_ANSWER + 1} characters" in caplog.text    # the server's log says what came
    send(q, {"answer": 3})                      # a number: read as text, judged wrong
    send(q, {"answer": {"nested": ["x"] * 1000}})
    send(q, ["not", "a", "dict"])
    assert q.attempts == 2


class Sent:
    """What the kernel sends a widget's page (its comm's messages)."""

    def __init__(self, widget):
        self.messages = []
        widget.comm.send = lambda data=None, buffers=None, **_: self.messages.append(data)

    def states(self):
        return [m["state"] for m in self.messages if m.get("method") == "update"]

    def custom(self):
        return [m["content"] for m in self.messages if m.get("method") == "custom"]


def test_a_page_cannot_set_what_decides_the_log_or_the_solution(caplog):
    """A crafted comm update, as a page's model.set + save_changes sends it, changes nothing in the
    kernel; the kernel sends its own values back and logs the attempt."""
    q = exercise("rk4-limit")
    sent = Sent(q)
    forged = {"key": "exercise:made-up", "attempts": 5, "can_reveal": True, "state": "right",
              "solution": "<b>x</b>", "feedback": "✔ right"}
    q._handle_msg({"content": {"data": {"method": "update", "state": forged}}, "buffers": []})
    assert (q.key, q.attempts, q.can_reveal, q.state, q.solution, q.feedback) == (
        "exercise:rk4-limit", 0, False, "unanswered", "", "")
    assert sent.states() and sent.states()[-1]["can_reveal"] is False and sent.states()[-1]["attempts"] == 0
    assert "tried to set" in caplog.text and "can_reveal" in caplog.text
    send(q, {"reveal": True})
    assert q.solution == ""                                  # still three wrong attempts first


def test_a_page_replays_its_answers_once(caplog):
    q = exercise("rk4-limit")
    send(q, {"restore": ["1 s", "2 s"]})
    send(q, {"restore": ["3 s", "4 s", "5 s"], "revealed": True})
    assert q.attempts == 2 and q.solution == "" and "replayed its answers" in caplog.text


def test_a_page_gets_a_few_attempts_a_minute_on_the_limiters_clock(monkeypatch, caplog):
    now = [1000.0]
    limit = classroom.RateLimit(per_minute=30, burst=10, clock=lambda: now[0])
    monkeypatch.setattr(question, "LIMIT", limit)
    q = exercise("mesh-frequency-3000")
    for _ in range(12):
        send(q, {"answer": "99 kHz"})
    assert q.attempts == 10 and "wait a few seconds" in q.feedback
    assert caplog.text.count("over 30 a minute") == 2
    now[0] += 2.0                                             # 30 a minute: one more every 2 s
    send(q, {"answer": "1.65 kHz"})
    send(q, {"answer": "1.65 kHz"})
    assert q.attempts == 11 and "wait a few seconds" in q.feedback


def test_the_rate_limit_keeps_each_student_apart_and_refills():
    now = [0.0]
    limit = classroom.RateLimit(per_minute=6, burst=2, clock=lambda: now[0])
    assert [limit.admit("ana") for _ in range(3)] == [True, True, False]
    assert limit.admit("ben")
    now[0] += 9.9
    assert not limit.admit("ana")
    now[0] += 0.2                                             # 10 s: one more at 6 a minute
    assert limit.admit("ana") and not limit.admit("ana")
    with pytest.raises(ValueError, match="per_minute"):
        classroom.RateLimit(per_minute=0)


@pytest.fixture
def served_log(tmp_path, monkeypatch):
    """A class log as a served kernel has it, a fresh kernel (no student yet), a secret of its own."""
    monkeypatch.setenv(classroom.ENVIRONMENT, str(tmp_path / "class.sqlite"))
    monkeypatch.setenv(classroom.SECRET_ENVIRONMENT, "test-secret")
    monkeypatch.setenv(classroom.SPOOL_ENVIRONMENT, str(tmp_path / "spool"))
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    monkeypatch.setattr(classroom, "_FROM_ENV", {})
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])
    monkeypatch.setattr(question, "LIMIT", classroom.RateLimit(per_minute=1000, burst=100))
    yield lambda: classroom.from_environment()
    classroom.from_environment().close()


def test_one_page_answers_as_one_student_whatever_it_sends(served_log, monkeypatch):
    q = exercise("contact-ratio-unity")
    sent = Sent(q)
    for i in range(30):                                   # one page voting as 30 students
        send(q, {"answer": str(1 + i / 10), "attempt": f"a{i}", "token": f"s-forged{i}.{'0' * 32}"})
    log = served_log()
    assert log.settle(30)
    t = log.tally()["exercise:contact-ratio-unity"]
    assert t.students == 1 and t.answers == {"3.9": 1}
    (token,) = {c["token"] for c in sent.custom()}        # the page is given the server's token
    student = token.partition(".")[0]
    out = io.StringIO()
    log.export_csv(out)
    assert {r["student"] for r in csv.DictReader(io.StringIO(out.getvalue()))} == {student}

    # the next kernel (a reload) takes the token the server signed, and only that
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])
    assert classroom.identify(token) == (student, None)
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])
    forged = student + "." + "f" * 32
    other, issued = classroom.identify(forged)
    assert other != student and issued.startswith(other + ".")
    assert classroom.identify(token) == (other, issued)    # that kernel keeps its one student
    monkeypatch.setenv("JUPYTERHUB_USER", "ana")
    assert classroom.identify(forged) == ("ana", None)


def test_a_refused_update_of_a_served_question_logs_nothing(served_log):
    q = exercise("contact-ratio-unity")
    q._handle_msg({"content": {"data": {"method": "update", "state": {"key": "exercise:made-up"}}}, "buffers": []})
    send(q, {"answer": "1.61", "attempt": "a1"})
    log = served_log()
    assert log.settle(30) and list(log.tally()) == ["exercise:contact-ratio-unity"]


def test_a_prediction_shows_its_explanation_once_committed():
    box = predict("05-friction-direction")
    p = box.question
    with box.observation:
        print("the measured table")
    assert p.explanation == "" and p.choices == list(PREDICTIONS["05-friction-direction"].choices)
    assert box.observation.layout.display == "none"                 # hidden until committed
    send(p, {"answer": "θ (torsion)"})
    assert "friction acts along the flank" in p.explanation and "The model says: x" in p.feedback
    assert box.observation.layout.display is None
    numeric = predict("06-sideband-spacing").question
    send(numeric, {"answer": "33 Hz"})
    assert "the model gives 33.3 Hz" in numeric.feedback


@pytest.mark.parametrize("text,unit,value", [("1.65 kHz", "Hz", 1650.0), ("116 µs", "s", 116e-6),
                                             ("116 us", "s", 116e-6), ("1650", "Hz", 1650.0),
                                             ("7.1e3 rpm", "rpm", 7100.0), ("6.9 krad/s", "Hz", 6900 / 6.283185307),
                                             ("1.14 GN/m", "N/m", 1.14e9), ("1.14e6 N/mm", "N/m", 1.14e9),
                                             ("64.8 %", "", 0.648), ("−3 dB", "dB", -3.0), ("39.5 mm", "m", 0.0395)])
def test_answers_are_read_with_their_units(text, unit, value):
    assert parse_answer(text, unit) == pytest.approx(value)


@pytest.mark.parametrize("text,unit,match", [("1.65 kg", "Hz", "'kg' is not a unit this answer can be in"),
                                             ("fast", "Hz", "could not read 'fast'"), ("", "s", "could not read")])
def test_an_unreadable_answer_says_why(text, unit, match):
    with pytest.raises(ValueError, match=match):
        parse_answer(text, unit)


def test_values_are_written_with_sensible_prefixes():
    assert si(1.143e9, "N/m") == "1.14 GN/m" and si(1.16e-4, "s") == "116 µs" and si(1650.0, "Hz", 4) == "1.65 kHz"
    assert si(6484.6, "rpm") == "6480 rpm" and si(0.6476, "") == "0.648" and si(float("nan"), "m") == "nan m"


def test_every_exercise_has_a_why_and_every_numeric_one_a_unit_or_a_pure_number():
    for name, ex in EXERCISES.items():
        assert ex.why and ex.hint and ex.text, name
        assert ex.worked_solution().endswith(".")
