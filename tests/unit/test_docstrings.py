"""Meta-tests in the manner of python-control: every public function documents every argument
and carries type hints, and every public class has a docstring."""

import inspect

import pytest

import gearlab

PUBLIC = ([getattr(gearlab, name) for name in gearlab.__all__ if name != "ui"]
          + [getattr(gearlab.acoustics, name) for name in gearlab.acoustics.__all__])
FUNCTIONS = [f for f in PUBLIC if inspect.isfunction(f)]
CLASSES = [c for c in PUBLIC if inspect.isclass(c)]


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f.__name__)
def test_every_argument_is_documented(fn):
    doc = inspect.getdoc(fn) or ""
    missing = [p for p in inspect.signature(fn).parameters if p not in ("self",) and p not in doc]
    assert doc and not missing, f"{fn.__name__} does not document {missing}"


@pytest.mark.parametrize("fn", FUNCTIONS, ids=lambda f: f.__name__)
def test_public_functions_have_type_hints(fn):
    sig = inspect.signature(fn)
    unhinted = [p.name for p in sig.parameters.values() if p.annotation is inspect.Parameter.empty
                and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    assert not unhinted and sig.return_annotation is not inspect.Signature.empty, f"{fn.__name__}: {unhinted}"


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)
def test_public_classes_are_documented(cls):
    assert inspect.getdoc(cls)
