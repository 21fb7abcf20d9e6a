"""Meta-tests in the manner of python-control: every public function documents every argument
(parsed as numpydoc: a ``name : type`` entry with a description, and a unit for every number),
carries type hints, and every public class has a docstring. A test of the test proves that a
broken docstring fails."""

import inspect
import re
import warnings

import pytest
from numpydoc.docscrape import FunctionDoc

import gearlab
import gearlab.plot
import gearlab.plot.views

PUBLIC = ([getattr(gearlab, name) for name in gearlab.__all__]
          + [getattr(gearlab.acoustics, name) for name in gearlab.acoustics.__all__]
          + [getattr(gearlab.plot.views, name) for name in gearlab.plot.views.__all__]
          + [gearlab.plot.plot, gearlab.plot.views_of, gearlab.plot.figure])
FUNCTIONS = [f for f in PUBLIC if inspect.isfunction(f)]
CLASSES = [c for c in PUBLIC if inspect.isclass(c)]

#: SI units and the words that say a number has none
UNIT = re.compile(r"(?<![\w])(s|Hz|m|mm|µm|N|N·m|N/m|N·s/m|rpm|rad|rad/s|rad/m|dB|kg|kg·m²|Pa|m/s|m/s²|m²|1/m|"
                  r"inches|px|%)(?![\w])|dimensionless|count|number of|integer|how many|rows|"
                  r"processes|realisations|harmonics|points|samples|bins|phases|teeth|grade|seed|index", re.I)


def problems(fn) -> list[str]:
    """What is wrong with ``fn``'s Parameters section (empty: nothing)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        doc = FunctionDoc(fn)
    entries = {}
    for p in doc["Parameters"]:
        for name in p.name.split(","):
            entries[name.strip().lstrip("*")] = p
    found = []
    for name, param in inspect.signature(fn).parameters.items():
        entry = entries.get(name)
        if entry is None:
            found.append(f"{name}: no '{name} : type' entry")
            continue
        if not entry.type.strip():
            found.append(f"{name}: no type")
        numeric = re.search(r"\b(float|int)\b", str(param.annotation)) and "bool" not in str(param.annotation) \
            and param.kind not in (param.VAR_KEYWORD, param.VAR_POSITIONAL)
        description = " ".join(entry.desc)
        if numeric and not UNIT.search(description + " " + entry.type):
            found.append(f"{name}: a number without a unit")
    return found


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f.__name__)
def test_every_argument_is_documented_with_type_and_unit(fn):
    assert not problems(fn), f"{fn.__module__}.{fn.__name__}: {problems(fn)}"


def _documented(x: float, n: int = 3) -> None:
    """A well documented function.

    Parameters
    ----------
    x : float
        A length, m.
    n : int
        How many.
    """


def _no_section(x: float, n: int = 3) -> None:
    """Mentions x and n in passing, but has no Parameters section."""


def _no_unit(x: float, n: int = 3) -> None:
    """Parameters
    ----------
    x : float
        A length.
    n : int
        How many.
    """


def _no_type(x: float, n: int = 3) -> None:
    """Parameters
    ----------
    x
        A length, m.
    n : int
        How many.
    """


def test_the_docstring_test_fails_on_a_broken_docstring():
    assert problems(_documented) == []
    assert problems(_no_section) == ["x: no 'x : type' entry", "n: no 'n : type' entry"]
    assert problems(_no_unit) == ["x: a number without a unit"]
    assert problems(_no_type) == ["x: no type"]


def test_mesh_stiffness_without_its_parameters_section_fails():
    """The review's case: ``mesh_stiffness`` once passed with its Parameters section deleted."""
    def stripped(pair, n: int = 360):
        pass
    stripped.__doc__ = re.sub(r"Parameters\n\s*-+\n.*?(?=\n\s*Returns)", "", gearlab.mesh_stiffness.__doc__, flags=re.S)
    assert "pair" in stripped.__doc__ and problems(stripped)


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f.__name__)
def test_public_functions_have_type_hints(fn):
    sig = inspect.signature(fn)
    unhinted = [p.name for p in sig.parameters.values() if p.annotation is inspect.Parameter.empty
                and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert not unhinted and sig.return_annotation is not inspect.Signature.empty, f"{fn.__name__}: {unhinted}"


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_public_classes_are_documented(cls):
    assert inspect.getdoc(cls)
