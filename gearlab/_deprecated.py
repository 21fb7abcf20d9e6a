"""Old names, kept for one release: each use warns (``DeprecationWarning``) with its new name."""

from __future__ import annotations

import functools
import warnings

#: the release that removes the old names
REMOVED_IN = "0.3"


def warn(old: str, new: str) -> None:
    """Say that ``old`` is deprecated in favour of ``new`` (attributed to the caller's caller)."""
    warnings.warn(f"{old} is deprecated and will be removed in gearlab {REMOVED_IN}: use {new}",
                  DeprecationWarning, stacklevel=3)


def renamed_function(new, old: str):
    """``new`` under its old name ``old``, warning on every call."""
    @functools.wraps(new)
    def old_name(*args, **kwargs):
        warn(f"{old}()", f"{new.__module__.removeprefix('gearlab.')}.{new.__name__}()")
        return new(*args, **kwargs)
    old_name.__name__ = old_name.__qualname__ = old
    old_name.__doc__ = f"Deprecated: the old name of :func:`{new.__name__}`."
    return old_name


def renamed_fields(**renames: str):
    """Class decorator for a dataclass: accept each old keyword ``old=`` for the field
    ``renames[old]`` in the constructor (and so in ``dataclasses.replace`` and saved files),
    and read it as an attribute, both with a warning. Given both, the old name wins: that is
    what ``dataclasses.replace(obj, old=…)`` means (it passes every other field as it is)."""
    def decorate(cls):
        init = cls.__init__

        @functools.wraps(init)
        def __init__(self, *args, **kwargs):
            for old, new in renames.items():
                if old in kwargs:
                    warn(f"{cls.__name__}({old}=…)", f"{cls.__name__}({new}=…)")
                    kwargs[new] = kwargs.pop(old)
            init(self, *args, **kwargs)
        cls.__init__ = __init__

        def old_attribute(new, old):
            def get(self):
                warn(f"{cls.__name__}.{old}", f"{cls.__name__}.{new}")
                return getattr(self, new)
            return property(get, doc=f"Deprecated: the old name of ``{new}``.")
        for old, new in renames.items():
            setattr(cls, old, old_attribute(new, old))
        cls._renamed_fields = dict(renames)           # the old names a saved file may still use
        return cls
    return decorate
