"""Each student's own variant of an exercise: its numbers drawn from a documented range, seeded
by the course's salt, the student's identity and the exercise's name.

The same student (the hub's user name, or the pseudonym the server signed for their browser:
:func:`gearlab.classroom.identify`) gets the same numbers on every reload and device; two students
usually get different ones. An exercise that varies (:data:`gearlab.lessons.VARIED`) says which
parameters it turns on, the values each may take, and the physical checks every variant must pass
(contact ratio above 1.2, no undercut, ...): a draw that fails them is drawn again, so none is
ever shown. Its question, answer, slips, worked solution and explanation are computed from the
variant by the same code that computes the course's own numbers.

The instructor chooses, per course:

* whether exercises vary: ``GEARLAB_VARIANTS=on`` (or ``off``; off by default), or ``enabled`` in
  the course file;
* the salt (``GEARLAB_VARIANT_SALT``, or ``salt`` in the course file): a new salt, new numbers for
  every student (next year's class);
* a fixed variant of an exercise for a worked example in class, the same for every student: the
  course's own numbers (``"base"``) or given ones.

The course file is TOML, named by ``GEARLAB_COURSE``::

    [variants]
    enabled = true
    salt = "ME412-2027"

    [variants.fixed]
    mesh-frequency-3000 = { teeth = 33, speed = 3000 }   # worked in class: everyone's
    contact-ratio-unity = "base"                         # the course's own numbers

The environment overrides the file.
"""

from __future__ import annotations

import hashlib
import os
import random
import tomllib
from dataclasses import dataclass, field
from typing import Callable, Mapping

__all__ = ["Course", "Space", "course", "draw", "label", "ENABLE_ENVIRONMENT", "SALT_ENVIRONMENT",
           "COURSE_ENVIRONMENT"]

#: switches variants on or off (``on``/``off``, ``1``/``0``, ``true``/``false``)
ENABLE_ENVIRONMENT = "GEARLAB_VARIANTS"
#: the course's salt
SALT_ENVIRONMENT = "GEARLAB_VARIANT_SALT"
#: the course file (TOML)
COURSE_ENVIRONMENT = "GEARLAB_COURSE"
_TRIES = 200
_SWITCH = {"on": True, "1": True, "true": True, "yes": True, "off": False, "0": False, "false": False, "no": False}


@dataclass(frozen=True)
class Space:
    """Where an exercise's variants come from.

    Attributes
    ----------
    values : mapping of str to tuple
        Each parameter's allowed values (SI units, or counts), drawn uniformly.
    base : mapping of str to object
        The course's own numbers (the variant every student gets with variants off).
    checks : callable
        Given a variant, the physical checks it fails (an empty list: none).
    """

    values: Mapping[str, tuple]
    base: Mapping[str, object]
    checks: Callable[..., list[str]] = field(default=lambda **_: [])

    def problems(self, variant: Mapping[str, object]) -> list[str]:
        """What is wrong with ``variant``: a parameter missing or outside its values, or a
        failed physical check."""
        missing = sorted(set(self.values) - set(variant))
        extra = sorted(set(variant) - set(self.values))
        if missing or extra:
            return [f"the parameters are {', '.join(self.values)}" + (f"; missing {', '.join(missing)}" if missing
                                                                      else f"; unknown {', '.join(extra)}")]
        outside = [f"{k} = {variant[k]!r} is not one of its values ({_span(v)})"
                   for k, v in self.values.items() if variant[k] not in v]
        return outside or list(self.checks(**variant))


def _span(values: tuple) -> str:
    return f"{min(values)!r} to {max(values)!r}, {len(values)} values" if len(values) > 6 else repr(values)


@dataclass(frozen=True)
class Course:
    """The instructor's choices (see the module doc).

    Attributes
    ----------
    enabled : bool
    salt : str
    fixed : mapping of str to (str or mapping)
        Exercise name → ``"base"`` or the parameters every student gets.
    """

    enabled: bool = False
    salt: str = ""
    fixed: Mapping[str, object] = field(default_factory=dict)


def course(environ: Mapping[str, str] | None = None, spaces: Mapping[str, Space] | None = None) -> Course:
    """The course's choices: the course file ``GEARLAB_COURSE`` names (if any), then
    ``GEARLAB_VARIANTS`` and ``GEARLAB_VARIANT_SALT`` over it.

    Parameters
    ----------
    environ : mapping of str to str, optional
        The environment; ``os.environ`` by default.
    spaces : mapping of str to Space, optional
        The exercises that vary, by name: a fixed variant must name one of them and lie in its
        space. :func:`gearlab.lessons.course_choices` passes the course's; without them the
        course file may fix no variant.

    Raises
    ------
    ValueError
        A course file that cannot be read, or a value out of place, naming it.
    """
    env = os.environ if environ is None else environ
    enabled, salt, fixed = False, "", {}
    path = env.get(COURSE_ENVIRONMENT, "").strip()
    if path:
        try:
            with open(path, "rb") as fh:
                table = tomllib.load(fh).get("variants", {})
        except (OSError, tomllib.TOMLDecodeError) as exc:
            raise ValueError(f"course file {path!r} ({COURSE_ENVIRONMENT}) cannot be read: {exc}") from None
        enabled, salt, fixed = table.get("enabled", False), table.get("salt", ""), table.get("fixed", {})
        if not isinstance(enabled, bool) or not isinstance(salt, str) or not isinstance(fixed, dict):
            raise ValueError(f"course file {path!r}: [variants] enabled must be true or false, salt a string and "
                             "fixed a table")
    switch = env.get(ENABLE_ENVIRONMENT, "").strip().lower()
    if switch:
        if switch not in _SWITCH:
            raise ValueError(f"{ENABLE_ENVIRONMENT}={switch!r}: it must be on or off")
        enabled = _SWITCH[switch]
    salt = env.get(SALT_ENVIRONMENT, salt)
    spaces = {} if spaces is None else spaces
    for name, choice in fixed.items():
        if name not in spaces:
            raise ValueError(f"course file {path!r}: [variants.fixed] {name!r} is not an exercise that varies; "
                             f"those are {', '.join(spaces) or 'none given'}")
        if choice != "base":
            problems = spaces[name].problems(choice) if isinstance(choice, dict) else ["not a table"]
            if problems:
                raise ValueError(f"course file {path!r}: [variants.fixed] {name}: {'; '.join(problems)} "
                                 "(give \"base\" or a table of its parameters)")
    return Course(enabled, salt, fixed)


def draw(space: Space, name: str, student: str, salt: str = "") -> dict[str, object]:
    """The variant of exercise ``name`` for ``student``: each parameter drawn from its values by a
    generator seeded with SHA-256 of (salt, student, name), drawn again until the physical checks
    pass.

    Raises
    ------
    RuntimeError
        When no variant passes the checks in 200 draws (the ranges are wrong).
    """
    seed = hashlib.sha256("\x1f".join((salt, student, name)).encode()).digest()
    rng = random.Random(int.from_bytes(seed[:16], "big"))
    for _ in range(_TRIES):
        variant = {k: rng.choice(tuple(v)) for k, v in space.values.items()}
        if not space.checks(**variant):
            return variant
    raise RuntimeError(f"no variant of {name!r} passed its checks in {_TRIES} draws: its ranges need fixing")


def label(variant: Mapping[str, object]) -> str:
    """A variant as the class log keeps it: ``"speed=2500 teeth=29"``."""
    return " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in sorted(variant.items()))
