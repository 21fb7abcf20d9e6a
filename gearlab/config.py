"""TOML run configurations: every parameter of a run, with the gearlab version and the seed.

A configuration has the tables ``[pair]``, ``[pair.pinion]``, ``[pair.gear]``, ``[operating]``,
``[scenario]`` and ``[run]`` (duration, dt, transient, sample_rate), plus ``gearlab_version``
at the top. :func:`save_config` writes one, :func:`load_config` reads and validates it::

    gearlab_version = "0.2.1"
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

import tomli_w

from . import _atomic
from .io import parameters_from_config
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


def _finite(values: dict, where: str) -> dict:
    """The values that a configuration holds (None is left out), refusing NaN and infinities."""
    for key, v in values.items():
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError(f"cannot write {where}.{key} = {v!r} to a configuration")
    return {k: v for k, v in values.items() if v is not None}


def to_toml(config: RunConfig, version: str) -> str:
    """The configuration as TOML text (written by ``tomli_w``, read back by ``tomllib``).

    Parameters
    ----------
    config : RunConfig
    version : str
        The gearlab version recorded with it.
    """
    pair = dataclasses.asdict(config.pair)
    document = {
        "gearlab_version": version,
        "pair": {**_finite({k: v for k, v in pair.items() if not isinstance(v, dict)}, "pair"),
                 "pinion": _finite(pair["pinion"], "pair.pinion"), "gear": _finite(pair["gear"], "pair.gear")},
        "operating": _finite(dataclasses.asdict(config.operating), "operating"),
        "scenario": _finite(dataclasses.asdict(config.scenario), "scenario"),
        "run": _finite(config.run_options(), "run"),
    }
    return "# gearlab run configuration\n" + tomli_w.dumps(document)


def save_config(path, config: RunConfig) -> None:
    """Write ``config`` as TOML (atomically)."""
    from . import __version__
    text = to_toml(config, __version__).encode()
    _atomic.write(path, lambda fh: fh.write(text))


#: the most bytes a configuration file may hold (one is about 2 kB)
MAX_CONFIG_BYTES = 1_000_000

_RUN_KEYS = ("duration", "dt", "transient", "sample_rate")


def load_config(path) -> RunConfig:
    """Read and validate a TOML configuration; errors name the file and what is wrong."""
    name = os.fspath(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_CONFIG_BYTES + 1)           # bounded: a device or a huge file is refused
        if len(raw) > MAX_CONFIG_BYTES:
            raise ValueError(f"configuration {name!r}: larger than {MAX_CONFIG_BYTES // 1000} kB; "
                             "a run configuration is about 2 kB")
        data = tomllib.loads(raw.decode("utf-8"))
    except OSError as exc:
        raise ValueError(f"configuration {name!r}: cannot read it ({exc.strerror})") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"configuration {name!r}: not valid TOML ({exc})") from None
    except RecursionError:
        raise ValueError(f"configuration {name!r}: nested too deeply; a run configuration's tables go two "
                         "levels deep at most ([pair.pinion])") from None
    try:
        pair, operating, scenario = parameters_from_config(data)
        run = data.get("run", {})
        if not isinstance(run, dict):
            raise ValueError(f"[run] must be a table of {', '.join(_RUN_KEYS)}, got {type(run).__name__}")
        unknown = set(run) - set(_RUN_KEYS)
        if unknown:
            raise ValueError(f"unknown [run] keys {sorted(unknown)}; it takes {', '.join(_RUN_KEYS)}")
        return RunConfig(pair, operating, scenario, **run)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"configuration {name!r}: {exc}") from None
