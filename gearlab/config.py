"""TOML run configurations: every parameter of a run, with the gearlab version and the seed.

A configuration has the tables ``[pair]``, ``[pair.pinion]``, ``[pair.gear]``, ``[operating]``,
``[scenario]`` and ``[run]`` (duration, dt, transient, sample_rate), plus ``gearlab_version``
at the top. :func:`save_config` writes one, :func:`load_config` reads and validates it::

    gearlab_version = "0.1.0"
    [operating]
    speed_rpm = 2000.0
    torque = 2340.7
    ...
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from dataclasses import dataclass

from .io import _atomic_write, parameters_from_config
from .params import GearPair, Operating, Scenario

__all__ = ["RunConfig", "save_config", "load_config"]


@dataclass(frozen=True)
class RunConfig:
    """Everything that defines a run."""

    pair: GearPair
    operating: Operating
    scenario: Scenario
    duration: float = 0.25
    dt: float | None = None
    transient: float | None = None
    sample_rate: float | None = None

    def run_options(self) -> dict:
        """The keyword arguments of :func:`gearlab.simulate` besides the parameter objects."""
        return {"duration": self.duration, "dt": self.dt, "transient": self.transient,
                "sample_rate": self.sample_rate}


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"cannot write {v!r} to a configuration")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise TypeError(f"cannot write {type(v).__name__} to a configuration")


def _table(name: str, values: dict) -> list[str]:
    lines = [f"[{name}]"]
    lines += [f"{k} = {_toml_value(v)}" for k, v in values.items() if not isinstance(v, dict) and v is not None]
    return lines + [""]


def to_toml(config: RunConfig, version: str) -> str:
    """The configuration as TOML text."""
    pair = dataclasses.asdict(config.pair)
    lines = ["# gearlab run configuration", f"gearlab_version = {_toml_value(version)}", ""]
    lines += _table("pair", pair) + _table("pair.pinion", pair["pinion"]) + _table("pair.gear", pair["gear"])
    lines += _table("operating", dataclasses.asdict(config.operating))
    lines += _table("scenario", dataclasses.asdict(config.scenario))
    lines += _table("run", config.run_options())
    return "\n".join(lines)


def save_config(path, config: RunConfig) -> None:
    """Write ``config`` as TOML (atomically)."""
    from . import __version__
    text = to_toml(config, __version__).encode()
    _atomic_write(path, lambda fh: fh.write(text))


def load_config(path) -> RunConfig:
    """Read and validate a TOML configuration; errors name the file and what is wrong."""
    name = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise ValueError(f"configuration {name!r}: cannot read it ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"configuration {name!r}: not valid TOML ({exc})") from None
    try:
        pair, operating, scenario = parameters_from_config(data)
        run = dict(data.get("run", {}))
        unknown = set(run) - {"duration", "dt", "transient", "sample_rate"}
        if unknown:
            raise ValueError(f"unknown [run] keys {sorted(unknown)}")
        return RunConfig(pair, operating, scenario, **run)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"configuration {name!r}: {exc}") from None
