"""The class view's per-question figures (issue 31, item 3): for an exercise how many tried, how
many got it right, the usual slips and the median attempts to the first right answer; for a
prediction the choices against what the model gives. The counts equal those computed from the
log's rows directly, read in one go or in increments."""

import random
import statistics
import time

from gearlab import classroom, gradebook
from gearlab.lessons import PREDICTIONS

EXERCISE = "exercise:mesh-frequency-3000"
PREDICTION = "prediction:01-pairs-in-contact"
SLIPS = ("a power of 1000 (×0.001): check the unit prefix (k, M, m, µ…)", "rpm where Hz is asked (×60)",
         "<b>not markup</b>")


def _class(log, students=20, seed=7):
    """Twenty students: each makes 1–5 attempts (some never right), wrong ones with a slip or
    none, and commits a prediction."""
    rng, t = random.Random(seed), 1_800_000_000.0
    choices = PREDICTIONS[PREDICTION.partition(":")[2]].choices
    for s in range(students):
        student = f"s{s:02d}"
        right_at = rng.choice([1, 2, 2, 3, 5, None])
        for n in range(1, (right_at or rng.randint(1, 4)) + 1):
            t += 1
            ok = n == right_at
            log.record(student, EXERCISE, "1650" if ok else str(n), ok, at=t,
                       slip="" if ok else rng.choice(SLIPS + ("",)))
        t += 1
        choice = rng.choice(choices)
        log.record(student, PREDICTION, choice, choice == "one or two, in turn", at=t)
    assert log.settle(30)


def _from_rows(rows):
    """The figures computed from the log's rows, oldest first."""
    mine = [r for r in rows if r.question == EXERCISE]
    tried = {r.student for r in mine}
    first, count = {}, {}
    for r in mine:
        count[r.student] = count.get(r.student, 0) + 1
        if r.correct:
            first.setdefault(r.student, count[r.student])
    slips = {}
    for r in mine:
        if r.slip:
            slips.setdefault(r.slip, set()).add(r.student)
    choices = {}
    for r in rows:
        if r.question == PREDICTION:
            choices[r.answer] = choices.get(r.answer, 0) + 1
    return (len(tried), len(first), {k: len(v) for k, v in slips.items()},
            statistics.median(first.values()), choices)


def test_the_figures_equal_the_logs(tmp_path):
    log = classroom.connect(tmp_path / "class.sqlite")
    follower = classroom.Follower(log)
    _class(log, students=8, seed=1)
    follower.update()                                   # read part of the class, then the rest
    _class(log, students=20, seed=7)                    # the first eight again, with more attempts
    follower.update()
    students, right, slips, median, choices = _from_rows(gradebook.read_log(log.url))
    for tally in (follower.tallies()[EXERCISE], log.tally()[EXERCISE]):
        assert (tally.students, tally.right, tally.slips, tally.median_attempts) == (students, right, slips, median)
        assert list(tally.slips.values()) == sorted(tally.slips.values(), reverse=True)   # most made first
    prediction = log.tally()[PREDICTION]
    assert sum(prediction.answers.values()) == 20 and prediction.slips == {} and prediction.median_attempts is None
    assert set(prediction.answers) <= set(choices)
    log.close()


def test_a_second_vote_starts_the_figures_afresh(tmp_path):
    log = classroom.connect(tmp_path / "class.sqlite")
    _class(log)
    log.reset(EXERCISE)
    log.record("ana", EXERCISE, "1", False, slip=SLIPS[1])
    log.record("ana", EXERCISE, "1650", True)
    assert log.settle(30)
    tally = log.tally()[EXERCISE]
    assert (tally.students, tally.right, tally.slips, tally.median_attempts) == (1, 1, {SLIPS[1]: 1}, 2)
    log.close()


def test_the_view_shows_the_figures_and_the_models_observation(tmp_path):
    from gearlab.ui.classview import ClassView
    log = classroom.connect(tmp_path / "class.sqlite")
    _class(log)
    students, right, slips, median, choices = _from_rows(gradebook.read_log(log.url))
    assert "one or two, in turn" in choices                              # so its bar is there
    view = ClassView(log, interval=0.05)
    try:
        deadline = time.monotonic() + 30
        while PREDICTION not in view.question.options and time.monotonic() < deadline:
            time.sleep(0.05)
        view.question.value = EXERCISE
        heading = view.heading.value
        assert f"<b>{students}</b> students answered" in heading
        assert f"median attempts to the first right answer: <b>{median:g}</b>" in heading
        assert f"<b>{max(slips.values())}</b> student" in heading and "&lt;b&gt;not markup&lt;/b&gt;" in heading
        assert "<b>not markup</b>" not in heading and "<b>not markup</b>" not in view.table.value
        assert "median attempts to right" in view.table.value
        view.question.value = PREDICTION
        assert "the model gives: <b>one or two, in turn</b>" in view.heading.value
        marked = view.bars.value.split("← what the model gives")[0].rsplit("<tr>", 1)[1]
        assert "one or two, in turn" in marked and "#1a7f37" in marked      # its bar, in green
    finally:
        view.close()
        log.close()
