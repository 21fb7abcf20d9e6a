"""Saving and loading responses: one NPZ file with every array, the mesh used and the run's
configuration (parameters, seed, step, gearlab version), so any figure can be regenerated.

Files are written atomically (to a temporary file beside the target, then renamed), so an
interrupted save never leaves a truncated file in place of a good one. The writer,
:func:`save_response` (and :func:`config_of`), lives beside :class:`~gearlab.simulate.Response`
in :mod:`gearlab.simulate`, whose ``Response.save`` calls it; this module reads the files back.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import zipfile

import numpy as np

from .model import MeshTable
from .params import Gear, GearPair, Operating, Scenario
from .simulate import Coordinates, Response, config_of, save_response

__all__ = ["save_response", "load_response", "config_of", "parameters_from_config"]


def _table(cls, table, where: str) -> dict:
    """The keyword arguments of ``cls`` that the configuration table ``where`` holds: a table
    with every field ``cls`` needs and none it does not know."""
    if table is None:
        raise ValueError(f"incomplete: the table [{where}] is missing")
    if not isinstance(table, dict):
        raise ValueError(f"[{where}] must be a table, got {type(table).__name__} {table!r:.40}")
    fields = dataclasses.fields(cls)
    renamed = getattr(cls, "_renamed_fields", {})                      # old names, read with a warning
    unknown = sorted(set(table) - {f.name for f in fields} - set(renamed))
    if unknown:
        raise ValueError(f"[{where}] has unknown keys {unknown}; {cls.__name__} takes "
                         f"{', '.join(f.name for f in fields)}")
    missing = [f.name for f in fields if f.default is dataclasses.MISSING
               and f.default_factory is dataclasses.MISSING and f.name not in {renamed.get(k, k) for k in table}]
    if missing:
        raise ValueError(f"[{where}] lacks {missing}")
    return dict(table)


def parameters_from_config(config: dict) -> tuple[GearPair, Operating, Scenario]:
    """Rebuild (and so re-validate) the parameter objects of a saved configuration.

    Raises
    ------
    ValueError
        Naming the table that is missing, not a table, or has keys the parameters do not
        know; or (``TypeError`` too) the parameter whose value is out of range or of the
        wrong type.
    """
    pair = _table(GearPair, config.get("pair"), "pair")
    pair["pinion"] = Gear(**_table(Gear, pair.get("pinion"), "pair.pinion"))
    pair["gear"] = Gear(**_table(Gear, pair.get("gear"), "pair.gear"))
    return (GearPair(**pair), Operating(**_table(Operating, config.get("operating"), "operating")),
            Scenario(**_table(Scenario, config.get("scenario"), "scenario")))


#: the most bytes a saved response may expand to (5 million samples of every array)
MAX_RESPONSE_BYTES = 2_000_000_000


def _check_arrays(name: str, data: dict, config: dict) -> None:
    """A loaded response's arrays and step must be what :func:`save_response` writes."""
    def bad(what):
        raise ValueError(f"{name!r} is not a gearlab response file ({what})")
    dt = config.get("dt")
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not (math.isfinite(dt) and dt > 0):
        bad(f"its step dt = {dt!r} is not a positive number of seconds")
    t = np.asarray(data.get("t"))
    if t.ndim != 1 or len(t) < 2 or not np.issubdtype(t.dtype, np.floating) or not np.all(np.isfinite(t)) \
            or not np.all(np.diff(t) > 0):
        bad("its times are not an increasing series of finite numbers")
    shapes = {"displacement": (len(t), 6), "velocity": (len(t), 6), "acceleration": (len(t), 6),
              "dte": (len(t),), "te": (len(t),), "mu": (len(t),), "mesh_force": (len(t),)}
    if "acceleration_std" in data:                     # (older files have none)
        shapes["acceleration_std"] = (6,)
    for key, shape in shapes.items():
        a = np.asarray(data.get(key))
        if a.shape != shape or not np.issubdtype(a.dtype, np.floating) or not np.all(np.isfinite(a)):
            bad(f"{key} is not {shape} finite numbers")


def _check_array_headers(archive: zipfile.ZipFile) -> None:
    """Each array's header against the bytes the archive holds for it, read before any array
    is allocated: a header may claim any shape (2**40 floats, 8 TiB, in a file of a few bytes)."""
    from numpy.lib import format as npy
    readers = {(1, 0): npy.read_array_header_1_0, (2, 0): npy.read_array_header_2_0}
    for info in archive.infolist():
        if not info.filename.endswith(".npy"):
            continue
        array = info.filename[:-4]
        with archive.open(info) as fh:
            try:
                version = npy.read_magic(fh)
                shape, _, dtype = readers[version](fh)
            except (KeyError, ValueError, SyntaxError):
                raise ValueError(f"its array {array!r} has no readable .npy header (version 1.0 or 2.0)") from None
            held = info.file_size - fh.tell()
        claimed = math.prod(shape) * dtype.itemsize
        if claimed > held:
            raise ValueError(f"its array {array!r} claims shape {shape} of {dtype} ({claimed:.3g} bytes) but the "
                             f"file holds {held} bytes for it")


def load_response(path: str | os.PathLike) -> Response:
    """Read the response that :func:`save_response` wrote; its parameters are re-validated.

    Parameters
    ----------
    path : str or path-like
        The ``.npz`` file.
    """
    name = os.fspath(path)
    try:
        with zipfile.ZipFile(path) as archive:         # refuse a zip bomb before expanding it
            size = sum(info.file_size for info in archive.infolist())
            if size > MAX_RESPONSE_BYTES:
                raise ValueError(f"it would expand to {size / 1e9:.1f} GB, past the {MAX_RESPONSE_BYTES / 1e9:g} GB "
                                 "a response can hold")
            _check_array_headers(archive)
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
        config = json.loads(str(data["config"]))
        if not isinstance(config, dict):
            raise ValueError("its configuration is not a table")
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, RecursionError) as exc:
        raise ValueError(f"{name!r} is not a gearlab response file ({exc})") from None
    _check_arrays(name, data, config)
    try:
        pair, operating, scenario = parameters_from_config(config)
        return Response(
            t=data["t"], dt=config["dt"], displacement=Coordinates(data["displacement"]),
            velocity=Coordinates(data["velocity"]), acceleration=Coordinates(data["acceleration"]),
            dte=data["dte"], te=data["te"], mu=data["mu"], mesh_force=data["mesh_force"],
            # files from 0.1 have no interval averages: the point samples stand in for them
            average_mesh_force=data.get("average_mesh_force", data["mesh_force"]),
            pair_loads=data["pair_loads"], pair=pair, operating=operating, scenario=scenario,
            mesh=MeshTable(data["mesh_breakpoints"], data["mesh_coefficients"], data["mesh_signs"]),
            transient=config["transient"], stability_limit=config["stability_limit"],
            limiting_mode=config["limiting_mode"], version=config["gearlab_version"],
            unstable=bool(config.get("unstable", False)), start=str(config.get("start", "")),
            acceleration_std=data.get("acceleration_std"))
    except (KeyError, TypeError, ValueError) as exc:
        what = f"it lacks {exc}" if isinstance(exc, KeyError) else str(exc)
        raise ValueError(f"{name!r} is not a gearlab response file ({what})") from None
