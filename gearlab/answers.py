"""The answer engine of the course: reading a typed answer, judging it, naming its slip.

An answer may carry its unit (``"1.65 kHz"``, ``"116 µs"``, ``"7.1e3 rpm"``); a bare number is
read in the exercise's unit. A wrong answer is diagnosed: a power of 1000, a percentage for a
fraction, rad/s for Hz, rpm for Hz, 10 log for 20 log, or the exercise's own usual slips (the
damped limit for the undamped one, the other gear) are named. The exercises themselves are
course content, in :mod:`gearlab.lessons`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Callable

__all__ = ["Exercise", "Prediction", "Feedback", "judge", "parse_answer", "si"]

_PREFIXES = {"p": 1e-12, "n": 1e-9, "µ": 1e-6, "μ": 1e-6, "u": 1e-6, "m": 1e-3, "k": 1e3, "M": 1e6, "G": 1e9}
_TWO_PI = 2 * math.pi
#: for each answer unit, the units an answer may be written in and their factor to it
_UNITS = {
    "Hz": {"Hz": 1.0, "1/s": 1.0, "rad/s": 1 / _TWO_PI, "rpm": 1 / 60, "rev/min": 1 / 60},
    "rpm": {"rpm": 1.0, "rev/min": 1.0, "Hz": 60.0, "rev/s": 60.0, "rad/s": 60 / _TWO_PI},
    "s": {"s": 1.0},
    "m": {"m": 1.0},
    "N/m": {"N/m": 1.0, "N/mm": 1e3, "N/µm": 1e6, "N/um": 1e6},
    "%": {"%": 1.0},
    "dB": {"dB": 1.0},
    "m/s²": {"m/s²": 1.0, "m/s^2": 1.0, "m/s2": 1.0},
    "": {"": 1.0, "%": 0.01},
}
#: the units :func:`si` writes with a prefix
_PREFIXED = ("Hz", "s", "m", "N", "N/m", "Pa", "J")
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def si(value: float, unit: str, digits: int = 3) -> str:
    """``value`` (SI) written with a prefix that keeps 1–3 digits before the point, e.g.
    ``si(1.143e9, "N/m") == "1.14 GN/m"``, ``si(1.16e-4, "s") == "116 µs"``.

    Parameters
    ----------
    value : float
        In SI units.
    unit : str
        The SI unit (no prefix); ``""`` for a dimensionless number.
    digits : int
        Significant digits.
    """
    if value == 0 or not math.isfinite(value) or unit not in _PREFIXED:
        return f"{float(f'{value:.{digits}g}'):g}" + (f" {unit}" if unit else "")      # 6480, not 6.48e+03
    exponent = min(max(int(math.floor(math.log10(abs(value)) / 3)) * 3, -12), 9)
    prefix = {-12: "p", -9: "n", -6: "µ", -3: "m", 0: "", 3: "k", 6: "M", 9: "G"}[exponent]
    return f"{value / 10 ** exponent:.{digits}g} {prefix}{unit}"


def parse_answer(text: str, unit: str) -> float:
    """A typed answer as a number in ``unit``: ``"1.65 kHz"`` → 1650.0 for ``unit="Hz"``.

    Parameters
    ----------
    text : str
        A number, optionally followed by a unit with or without an SI prefix.
    unit : str
        The unit the exercise asks for (``"Hz"``, ``"s"``, ``"N/m"``, ``"rpm"``, ``"%"``,
        ``"dB"``, ``"m"``, ``"m/s²"``, or ``""`` for a dimensionless number).

    Raises
    ------
    ValueError
        Saying what could not be read, and in which units the answer may be written.
    """
    if not isinstance(text, (str, int, float)) or isinstance(text, bool):
        raise ValueError(f"the answer should be a number{' in ' + unit if unit else ''}")
    match = _NUMBER.match(str(text).replace("−", "-").replace(",", ""))
    if not match:
        raise ValueError(f"could not read {str(text)[:40]!r} as a number"
                         f"{' (in ' + unit + ', or with its unit)' if unit else ''}")
    number, written = float(match.group(1)), match.group(2).replace(" ", "")
    known = _UNITS.get(unit, {unit: 1.0})
    if not written:                                   # a bare number is in the asked unit
        return number
    if written in known:
        return number * known[written]
    if written[:1] in _PREFIXES and written[1:] in known and written[1:]:
        return number * _PREFIXES[written[:1]] * known[written[1:]]
    accepted = ", ".join(u for u in known if u) or "no unit"
    raise ValueError(f"{written!r} is not a unit this answer can be in: write it in {accepted}"
                     f" (with a prefix such as k, M, m or µ if you like)")


@dataclass(frozen=True)
class Exercise:
    """One exercise.

    Attributes
    ----------
    question : str or callable
        The question (a callable returns it, for questions that quote computed numbers).
    answer : callable
        Computes the right answer with gearlab, in ``unit``.
    rel_tol, abs_tol : float
        How close is right.
    hint : str
        Shown with a wrong answer.
    unit : str
        The answer's unit (see :func:`parse_answer`).
    why : str
        One line shown with a right answer.
    worked : callable, optional
        The worked solution as text (computed), revealed after three wrong attempts.
    slips : tuple of (str, callable)
        Usual wrong answers of this exercise: (what the slip is, its value).
    choices : tuple of str
        For a categorical answer, the options offered.
    """

    question: str | Callable[[], str]
    answer: Callable[[], object]
    rel_tol: float = 0.01
    abs_tol: float = 0.0
    hint: str = ""
    unit: str = ""
    why: str = ""
    worked: Callable[[], str] | None = None
    slips: tuple = ()
    choices: tuple = ()

    @property
    def text(self) -> str:
        """The question as shown."""
        return self.question() if callable(self.question) else self.question

    def worked_solution(self) -> str:
        """The worked solution (the computed answer, and how)."""
        right = self.answer()
        value = right if isinstance(right, str) else si(float(right), self.unit, 4)
        return (self.worked() + " " if self.worked else "") + f"Answer: {value}."


@dataclass(frozen=True)
class Prediction:
    """A question asked before an interactive: the student commits, then reads what happens.

    Attributes
    ----------
    question : str
    choices : tuple of str
        The options (a prediction is a choice; ``()`` with a ``unit`` asks for a number).
    explanation : str or callable
        Shown once the prediction is committed (HTML allowed).
    expected : callable, optional
        What the model gives (a choice, or a number in ``unit``), to say how the prediction did.
    unit : str
        For a numeric prediction.
    rel_tol : float
        How close a numeric prediction counts as right.
    """

    question: str
    choices: tuple = ()
    explanation: str | Callable[[], str] = ""
    expected: Callable[[], object] | None = None
    unit: str = ""
    rel_tol: float = 0.05

    @property
    def text(self) -> str:
        """The question as shown."""
        return self.question

    def explain(self) -> str:
        """The explanation shown after the commitment."""
        return self.explanation() if callable(self.explanation) else self.explanation


@dataclass(frozen=True)
class Feedback:
    """The verdict on one answer; shows itself as a sentence in a notebook.

    Attributes
    ----------
    ok : bool
    message : str
    slip : str
        The named slip a wrong answer shows (empty if none was recognised).
    """

    ok: bool
    message: str
    slip: str = field(default="")

    def _repr_markdown_(self) -> str:
        return ("✅ " if self.ok else "❌ ") + self.message

    def __repr__(self) -> str:
        return ("right: " if self.ok else "not yet: ") + self.message

    def __bool__(self) -> bool:
        return self.ok



#: (slip, factor): a bare number off by one of these factors is that slip
_FACTOR_SLIPS = (("a percentage where a fraction is asked (×100)", 100.0),
                 ("a fraction where a percentage is asked (÷100)", 0.01),
                 ("rad/s where Hz is asked (×2π)", _TWO_PI), ("Hz where rad/s is meant (÷2π)", 1 / _TWO_PI),
                 ("rpm where Hz is asked (×60)", 60.0), ("Hz where rpm is asked (÷60)", 1 / 60))


def _diagnose(ex: Exercise, value: float, right: float) -> str:
    """The named slip that ``value`` shows, or ''."""
    def near(a, b):
        return b != 0 and math.isclose(a, b, rel_tol=max(ex.rel_tol, 1e-3), abs_tol=ex.abs_tol)
    for slip, fn in ex.slips:
        if near(value, fn()):
            return slip
    if ex.unit == "dB" and (near(value, 2 * right) or near(value, right / 2)):
        return "10 log10 and 20 log10 confused: a pressure level is 20 log10 of the pressure ratio"
    for k in (1e3, 1e-3, 1e6, 1e-6, 1e9, 1e-9):
        if near(value, right * k):
            return f"a power of 1000 (×{k:g}): check the unit prefix (k, M, m, µ…)"
    for slip, factor in _FACTOR_SLIPS:
        for k in (1.0, 1e3, 1e-3):
            if near(value, right * factor * k):
                return slip + (" and a power of 1000" if k != 1 else "")
    return ""


def judge(ex: Exercise, answer: object) -> Feedback:
    """Compare ``answer`` with exercise ``ex``'s computed solution; say what is off if wrong.

    Parameters
    ----------
    ex : Exercise
    answer : str or float
        A number (in the exercise's unit), a text with its unit (``"1.65 kHz"``), or for a
        categorical exercise one of its choices.
    """
    right = ex.answer()
    if isinstance(right, str):
        ok = isinstance(answer, str) and answer.strip().lower() == right.lower()
        return Feedback(ok, f"“{answer}” is right: {ex.why}" if ok
                        else f"“{answer}” is not it. Hint: {ex.hint}")
    try:
        value = parse_answer(answer, ex.unit)
    except ValueError as exc:
        return Feedback(False, str(exc))
    shown = si(value, ex.unit, 4)
    if math.isclose(value, right, rel_tol=ex.rel_tol, abs_tol=ex.abs_tol):
        return Feedback(True, f"{shown} is right: {ex.why}")
    slip = _diagnose(ex, value, right)
    if slip:
        return Feedback(False, f"{shown} is not it — it looks like {slip}.", slip)
    direction = "too large" if value > right else "too small"
    return Feedback(False, f"{shown} is {direction}. Hint: {ex.hint}")
