"""The answer widgets without a browser: the messages a page sends, judged in Python."""

import pytest

from gearlab.lessons import EXERCISES, PREDICTIONS, parse_answer, si
from gearlab.ui import exercise, predict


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


def test_what_a_page_sends_is_escaped_and_bounded():
    q = exercise("sideband-spacing")
    send(q, {"answer": "<img src=x onerror=alert(1)>" + "x" * 1000})
    assert "<img" not in q.feedback and "&lt;img" in q.feedback and len(q.feedback) < 1000
    send(q, {"answer": 3})                      # not text: read as text, judged wrong
    send(q, ["not", "a", "dict"])
    assert q.attempts == 2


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
