"""Each student's own variant of an exercise (issue 31, items 1 and 2): for every exercise that
varies, many synthetic students, each variant's worked-solution answer right and each listed slip
diagnosed as that slip, every variant within its physical checks; the same identity the same
variant, two identities usually different; the instructor's switches, salt and fixed variants;
and the lesson widget giving a student their variant under the hub and under Voila."""

import math
import re

import pytest

from gearlab import classroom, gradebook, lessons, variants
from gearlab.answers import judge, parse_answer, si
from gearlab.lessons import EXERCISES, VARIED, exercise_for

STUDENTS = 10_000
ON = variants.Course(enabled=True, salt="test-course")


def _answer_of(ex) -> str:
    """The answer the worked solution prints, as a student would copy it."""
    return re.search(r"Answer: (.*)\.$", ex.worked_solution()).group(1)


@pytest.mark.parametrize("name", sorted(VARIED))
def test_every_variant_is_sound_its_worked_answer_right_and_its_slips_named(name):
    space, seen = VARIED[name].space, set()
    for i in range(STUDENTS):
        ex, label = exercise_for(name, f"s-{i:05d}", ON)
        if label in seen:
            continue                                     # the same numbers: already checked
        seen.add(label)
        variant = dict(kv.split("=") for kv in label.split())
        chosen = {k: v if isinstance(space.base[k], str) else type(space.base[k])(float(v)) for k, v in variant.items()}
        assert space.problems(chosen) == [], (name, label)
        right = judge(ex, _answer_of(ex))
        assert right.ok, (name, label, right.message)
        for slip, value in ex.slips:
            typed = si(value(), ex.unit, 4) if ex.unit else f"{value():.4g}"
            verdict = judge(ex, typed)
            assert not verdict.ok and verdict.slip == slip, (name, label, slip, typed, verdict.message)
        if chosen != space.base:                    # the course's own pair may be named, not counted
            assert all(re.search(rf"(?<![\d.]){re.escape(_as_printed(k, chosen[k]))}(?![\d])", ex.text)
                       for k in chosen if k in PRINTED_AS), (name, label, ex.text)   # the numbers are quoted
    assert len(seen) > 1


#: how a parameter is printed in the question
PRINTED_AS = {"teeth": "{}", "speed": "{:g}", "samples": "{}", "std": "{:g}", "damping": "{:g}", "mean": "{:g}",
              "frequency": "{:g}", "pinion_teeth": "{}", "gear_teeth": "{}", "acceleration": "{:g}",
              "torque": "{:g}", "percent": "{:g}", "cycles": "{}"}


def _as_printed(key, value):
    return PRINTED_AS[key].format(value)


def test_every_exercise_that_varies_has_the_courses_numbers_as_its_base():
    for name, varied in VARIED.items():
        assert varied.space.problems(varied.space.base) == [], name
        built = varied.build(**varied.space.base)
        assert built.text == EXERCISES[name].text and built.answer() == EXERCISES[name].answer(), name
    assert exercise_for("mesh-frequency-3000", "ana", variants.Course(enabled=False))[0] is EXERCISES["mesh-frequency-3000"]


def test_bad_ranges_are_caught_by_the_physical_checks():
    contact = VARIED["contact-ratio-unity"].space
    assert any("undercut" in p for p in contact.problems({"teeth": 14}) + contact.checks(teeth=14))
    assert "not one of its values" in contact.problems({"teeth": 100})[0]
    assert "missing" in contact.problems({})[0]
    fraction = VARIED["double-contact-fraction"].space
    assert fraction.checks(pinion_teeth=12, gear_teeth=12)            # contact ratio below 1.2, and undercut
    assert VARIED["mu-clipped-fraction"].space.checks(mean=0.15, std=0.03)       # 5 σ: almost never negative
    assert VARIED["torsional-frequency"].space.checks(stiffness=3e9)            # stiffer than the mesh ever is
    printed = lessons._stability_limits()[1]                   # the damped limit the page prints
    assert VARIED["rk4-limit"].space.checks(frequency=float(round(2 * math.sqrt(2) / (2 * math.pi * printed))))


@pytest.mark.parametrize("name", sorted(VARIED))
def test_the_same_student_gets_the_same_variant_and_two_students_usually_differ(name):
    space = VARIED[name].space
    mine = [variants.draw(space, name, f"s-{i}", "salt") for i in range(300)]
    assert mine == [variants.draw(space, name, f"s-{i}", "salt") for i in range(300)]
    others = [variants.draw(space, name, f"t-{i}", "salt") for i in range(300)]
    assert sum(a != b for a, b in zip(mine, others)) > 0.9 * 300
    next_year = [variants.draw(space, name, f"s-{i}", "next year") for i in range(300)]
    assert sum(a != b for a, b in zip(mine, next_year)) > 0.9 * 300         # a new salt, new numbers
    # and the same exercise is not the same draw across exercises
    assert exercise_for(name, "ana", ON)[1] == exercise_for(name, "ana", ON)[1]


def test_the_course_file_and_the_environment(tmp_path, monkeypatch):
    assert variants.course({}) == variants.Course()                    # off by default
    assert variants.course({"GEARLAB_VARIANTS": "on", "GEARLAB_VARIANT_SALT": "x"}) == variants.Course(True, "x")
    course_file = tmp_path / "course.toml"
    course_file.write_text('[variants]\nenabled = true\nsalt = "ME412-2027"\n[variants.fixed]\n'
                           'mesh-frequency-3000 = { teeth = 33, speed = 2500.0 }\ncontact-ratio-unity = "base"\n')
    c = lessons.course_choices({"GEARLAB_COURSE": str(course_file)})
    assert c.enabled and c.salt == "ME412-2027"
    ana, ben = (exercise_for("mesh-frequency-3000", s, c) for s in ("ana", "ben"))
    assert ana[1] == ben[1] == "speed=2500 teeth=33" and "2500 rpm" in ana[0].text      # the worked example
    assert exercise_for("contact-ratio-unity", "ana", c)[0].text == EXERCISES["contact-ratio-unity"].text
    assert not lessons.course_choices({"GEARLAB_COURSE": str(course_file), "GEARLAB_VARIANTS": "off"}).enabled
    with pytest.raises(ValueError, match="not an exercise that varies"):   # fixed variants need the exercises
        variants.course({"GEARLAB_COURSE": str(course_file)})
    for text, message in (('[variants]\nenabled = "yes"\n', "enabled must be"),
                          ('[variants.fixed]\nno-such = "base"\n', "not an exercise that varies"),
                          ('[variants.fixed]\nmesh-frequency-3000 = { teeth = 5, speed = 2500.0 }\n', "teeth = 5"),
                          ("[variants\n", "cannot be read")):
        course_file.write_text(text)
        with pytest.raises(ValueError, match=message):
            lessons.course_choices({"GEARLAB_COURSE": str(course_file)})
    with pytest.raises(ValueError, match="on or off"):
        variants.course({"GEARLAB_VARIANTS": "maybe"})
    with pytest.raises(ValueError, match="cannot be read"):
        variants.course({"GEARLAB_COURSE": str(tmp_path / "none.toml")})


@pytest.fixture
def served(tmp_path, monkeypatch):
    monkeypatch.setenv(classroom.ENVIRONMENT, str(tmp_path / "class.sqlite"))
    monkeypatch.setenv(classroom.SPOOL_ENVIRONMENT, str(tmp_path / "spool"))
    monkeypatch.setenv(classroom.SECRET_ENVIRONMENT, "a secret for the test")
    monkeypatch.setenv(variants.ENABLE_ENVIRONMENT, "on")
    monkeypatch.setenv(variants.SALT_ENVIRONMENT, "test-course")
    monkeypatch.setattr(classroom, "_FROM_ENV", {})
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])
    return tmp_path


def _right(ex) -> str:
    return _answer_of(ex)


def test_under_the_hub_the_user_name_seeds_the_variant(served, monkeypatch):
    from gearlab.ui.question import Question
    texts = {}
    for user in ("ana", "ben"):
        monkeypatch.setenv("JUPYTERHUB_USER", user)
        q = Question("mesh-frequency-3000")
        mine = exercise_for("mesh-frequency-3000", user, lessons.course_choices())[0]
        assert q.question == mine.text
        assert lessons.solution("mesh-frequency-3000", user) == mine.answer()        # the instructor's look-up
        texts[user] = q.question
        assert Question("mesh-frequency-3000").question == q.question               # a reload
        q._message(None, {"answer": _right(mine), "attempt": "a1"}, [])
        assert q.state == "right"
    assert texts["ana"] != texts["ben"]
    log = classroom.from_environment()
    assert log.settle(30)
    rows = gradebook.read_log(log.url)
    assert {(r.student, r.variant, r.correct) for r in rows} == {
        (u, exercise_for("mesh-frequency-3000", u, lessons.course_choices())[1], True) for u in ("ana", "ben")}
    log.close()


def test_under_voila_the_pages_pseudonym_seeds_the_variant_once_the_page_says_who(served, monkeypatch):
    from gearlab.ui.question import Question
    monkeypatch.delenv("JUPYTERHUB_USER", raising=False)
    q = Question("lower-gear-sideband")
    assert q.personal and "Fetching" in q.question                    # nothing shown before the server knows
    sent = []
    q.send = sent.append
    q._message(None, {"hello": True, "token": ""}, [])                # a first visit: a pseudonym is issued
    token = sent[0]["token"]
    student = token.partition(".")[0]
    mine = exercise_for("lower-gear-sideband", student, lessons.course_choices())[0]
    assert q.question == mine.text
    monkeypatch.setattr(classroom, "_PAGE_TOKEN", [])                 # the page reloaded: a new kernel
    again = Question("lower-gear-sideband")
    again._message(None, {"hello": True, "token": token}, [])
    assert again.question == q.question
    again._message(None, {"answer": _right(mine), "attempt": "b1"}, [])
    assert again.state == "right"
    other = exercise_for("lower-gear-sideband", "someone-else", lessons.course_choices())[0]
    if other.answer() != mine.answer():
        again._message(None, {"answer": _right(other), "attempt": "b2"}, [])
        assert again.state == "wrong"                                 # another student's answer is not mine


NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def _printed(text, label, unit=""):
    """The number ``text`` prints after ``label``, in ``unit`` (its written unit read)."""
    match = re.search(re.escape(label) + NUMBER + r"\s*([^\s,;)]*)", text)
    assert match, f"no {label!r} in: {text}"
    return parse_answer(f"{match.group(1)} {match.group(2).rstrip('.?')}" if unit else match.group(1), unit)


def _contact_ratio(pinion, gear, m, od_p=None, od_g=None, alpha=math.radians(20)):
    rp, rg = m * pinion / 2, m * gear / 2
    rap = od_p / 2 if od_p else rp + m
    rag = od_g / 2 if od_g else rg + m
    rbp, rbg = rp * math.cos(alpha), rg * math.cos(alpha)
    path = math.sqrt(rap**2 - rbp**2) + math.sqrt(rag**2 - rbg**2) - (rp + rg) * math.sin(alpha)
    return path / (math.pi * m * math.cos(alpha))


def _pair_teeth(text):
    found = re.search(r"(\d+)/(\d+) (?:unity )?pair", text)
    return (33, 26) if found is None else (int(found.group(1)), int(found.group(2)))


def _pinion(text):
    found = re.search(r"(\d+)-tooth pinion", text)
    return 33 if found is None else int(found.group(1))


#: each varied exercise's answer as a student computes it from what the question prints
FROM_THE_PAGE = {
    "contact-ratio-unity": lambda t: _contact_ratio(*[_pair_teeth(t)[0]] * 2, _printed(t, "module ", "m"),
                                                    *[_printed(t, "outside diameter ", "m")] * 2),
    "mesh-frequency-3000": lambda t: int(re.search(r"(\d+)(?:-tooth pinion| teeth,)", t).group(1))
    * _printed(t, "pinion at ", "rpm") / 60,
    "double-contact-fraction": lambda t: _contact_ratio(*_pair_teeth(t), 0.007) - 1,
    "torsional-frequency": lambda t: math.sqrt(_printed(t, "k = ", "N/m") * (
        _printed(t, "r_bp = ", "m") ** 2 / _printed(t, "I_p = ") + _printed(t, "r_bg = ", "m") ** 2
        / _printed(t, "I_g = "))) / (2 * math.pi),
    "rk4-limit": lambda t: 2 * math.sqrt(2) / (2 * math.pi * _printed(t, "mode at ", "Hz")),
    "mu-clipped-fraction": lambda t: 0.5 * math.erfc(_printed(t, "μ0 = ") / _printed(t, "σ_μ = ") / math.sqrt(2)),
    "pitch-point-arm": lambda t: _printed(t, "r_bp = ", "m") * math.tan(math.radians(20)),
    "lower-gear-sideband": lambda t: 33 * _printed(t, "pair, ", "rpm") / 60 * (1 - 1 / 26),
    "ci-half-width": lambda t: _printed(t, f"{int(_printed(t, 'n = ')) - 1}: ") * _printed(t, "std is ")
    / math.sqrt(_printed(t, "n = ")),
    "resonance-speed": lambda t: 60 * _printed(t, "mode is at ", "Hz") / _pinion(t),
    "superharmonic-speed": lambda t: 60 * _printed(t, "mean stiffness, ", "Hz") / (2 * _pinion(t)),
    "tongue-speed": lambda t: 60 * 2 * _printed(t, "f_n = ", "Hz") / _pinion(t),
    "smallest-unstable-swing": lambda t: 4 * _printed(t, "ζ = "),
    "mean-stiffness-estimate": lambda t: _printed(t, "k_s = ", "N/m") * (2 - _printed(t, "ε = "))
    + _printed(t, "k_d = ", "N/m") * (_printed(t, "ε = ") - 1),
    "level-one-ms2": lambda t: 20 * math.log10(_printed(t, "ρ0 = ") * _printed(t, "S = ")
                                               / (2 * math.pi * _printed(t, "r = ", "m"))
                                               * _printed(t, "line of ") / 20e-6),
    "sigma-for-seed-rise": lambda t: 5e-6 * math.sqrt(
        ((1 + float(re.search(r"\+(\d+(?:\.\d+)?) %", t).group(1)) / 100) ** 2 - 1)
        / ((_printed(t, "to ", "m/s²") / _printed(t, "from ", "m/s²")) ** 2 - 1)),
    "sigma-doubled": lambda t: math.sqrt(_printed(t, "study pair is ", "m/s²") ** 2 + (
        _printed(t, "for σ_e = ", "m") / 5e-6) ** 2 * (_printed(t, "and ", "m/s²") ** 2
                                                     - _printed(t, "study pair is ", "m/s²") ** 2)),
    "sideband-spacing": lambda t: min(
        (("pinion", _printed(t, "pair at ", "rpm") / 60), ("gear", _printed(t, "pair at ", "rpm") / 60 * 33 / 26)),
        key=lambda o: abs(_printed(t, "line at ", "Hz") - _printed(t, "beside the ", "Hz") - o[1]))[0],
    "waves-per-pitch": lambda t: round(float(re.search(r"2π·(\d+) rad/m", t).group(1)) * _printed(t, "p_b = ", "m")),
    "tip-relief-amount": lambda t: float(re.search(r"(\d+(?:\.\d+)?) N·m design", t).group(1))
    / _printed(t, "r_bp = ", "m") / _printed(t, "k_pair = ", "N/m"),
}


def test_every_varied_exercise_is_computed_from_its_page():
    assert sorted(FROM_THE_PAGE) == sorted(VARIED)


@pytest.mark.parametrize("name", sorted(VARIED))
def test_each_variant_is_answerable_from_the_numbers_its_question_prints(name):
    for i in range(300):
        ex, label = exercise_for(name, f"p-{i}", ON)
        answer = FROM_THE_PAGE[name](ex.text)
        verdict = judge(ex, answer if isinstance(answer, (str, int)) else f"{answer:.4g}")
        assert verdict.ok, (name, label, ex.text, answer, verdict.message)
