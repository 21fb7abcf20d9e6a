"""The settings of every gearlab server, written once: :data:`TABLE` (and :data:`KERNEL_ENV` for
the kernels' environment), from which each form a server reads is derived.

* ``make app``, ``noise``, ``lessons`` and ``class`` pass :func:`flags` ``("app")`` on Voila's
  command line (``python -m gearlab.serving.settings --flags app`` prints them);
* ``make serve`` runs Voila in ``apps/``, whose ``voila.py`` calls :func:`configure` ``(c, "serve")``;
* a hub's single-user servers take :func:`flags` ``("hub")`` as their arguments.

A server's own command line comes after these and overrides them (the tests shorten the cull).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

__all__ = ["KINDS", "TABLE", "KERNEL_ENV", "config", "flags", "configure", "kernel_env"]

#: the servers: one person's (``make app``, ``noise``, ``lessons``, ``class``), a class's on one
#: machine (``make serve``), and a hub student's single-user server (Voila as an extension)
KINDS = ("app", "serve", "hub")

_CAPPED = "gearlab.serving.managers.CappedKernelManager"
_METER = "gearlab.serving.meter.MeteredConnection"

#: option → its value on each of :data:`KINDS` (None: left to Voila's or jupyter-server's default)
TABLE: dict[str, tuple[Any, Any, Any]] = {
    # loopback unless the command line chooses an address; no browser opened on the server
    "Voila.ip": ("127.0.0.1", "127.0.0.1", None),
    "Voila.open_browser": (False, False, None),
    # students see messages, never tracebacks or the notebook's code
    "VoilaConfiguration.show_tracebacks": (False, False, False),
    "VoilaConfiguration.strip_sources": (True, True, True),
    # the kernels: a cap (a page past it takes a closed page's kernel, or is refused), a culler
    # that spares a page being drawn; under a hub it is the server's manager
    "VoilaConfiguration.multi_kernel_manager_class": (_CAPPED, _CAPPED, None),
    "ServerApp.kernel_manager_class": (None, None, _CAPPED),
    "CappedKernelManager.max_kernels": (8, 40, 3),
    # a kernel whose page has gone is shut down after 2 idle minutes; an open page keeps its own,
    # and so does a page still being drawn (CappedKernelManager.cull_kernel_if_idle)
    "MappingKernelManager.cull_idle_timeout": (120, 120, 120),
    "MappingKernelManager.cull_interval": (30, 30, 30),
    "MappingKernelManager.cull_connected": (False, False, False),
    # a class's pool preheats a kernel at a time, each yielding the cores to the server
    "MappingKernelManager.kernel_manager_class": (None, "gearlab.serving.managers.TurnTakingKernelManager", None),
    "KernelManager.client_class": ("gearlab.serving.client.RepollingKernelClient",) * 3,
    "KernelManager.transport": (None, "ipc", None),        # Unix sockets, not TCP ports
    # each page's messages to its kernel metered; a shared server's to 5 a second after a burst
    "Voila.kernel_websocket_connection_class": (_METER, _METER, None),
    "ServerApp.kernel_websocket_connection_class": (None, None, _METER),
    "MeteredConnection.rate": (None, 5, 5),
    # a class's server paces the pages each client address opens (4 at once, then 6 a minute)
    "Voila.identity_provider_class": (None, "gearlab.serving.pacing.PacedIdentityProvider", None),
    # a hub student's server shows the course's files read-only, and serves Voila only: no
    # terminal, no kernel started nor code run from the REST API (gearlab.hubauth), and on a
    # page's kernel connection only the widgets' messages (as Voila's own server)
    "ServerApp.terminals_enabled": (None, None, False),
    "ServerApp.authorizer_class": (None, None, "gearlab.hubauth.VoilaOnlyAuthorizer"),
    "MappingKernelManager.allowed_message_types": (None, None, [
        "comm_open", "comm_close", "comm_msg", "comm_info_request", "kernel_info_request", "shutdown_request"]),
    # a class's pool: 8 kernels ready before anyone asks, refilled a minute after a rush
    "VoilaConfiguration.preheat_kernel": (None, True, None),
    "VoilaConfiguration.default_pool_size": (None, 8, None),
    "VoilaKernelManager.fill_delay": (None, 60, None),
    "Voila.logging_config": (None, {"loggers": {"Voila": {"level": "INFO"}}}, None),
}

#: variable → its value in the kernels of each of :data:`KINDS` (None: not set)
KERNEL_ENV: dict[str, tuple[str | None, str | None, str | None]] = {
    "GEARLAB_MAX_SHARE": (None, "0.1", "0.1"),             # a page sending nonstop: a tenth of a core
    "GEARLAB_KERNEL_MEMORY": (None, "1500M", None),        # past it, a MemoryError in that kernel
    "JUPYTER_WIDGETS_ECHO": (None, "0", "0"),              # a page is alone on its kernel: no echo
}


def _column(table: dict, kind: str) -> dict:
    if kind not in KINDS:
        raise ValueError(f"kind = {kind!r}: it is one of {', '.join(KINDS)}")
    i = KINDS.index(kind)
    return {name: values[i] for name, values in table.items() if values[i] is not None}


def kernel_env(kind: str) -> dict[str, str]:
    """The environment the kernels of a server of ``kind`` (one of :data:`KINDS`) get."""
    return _column(KERNEL_ENV, kind)


def config(kind: str) -> dict[str, dict[str, Any]]:
    """The settings of a server of ``kind`` (one of :data:`KINDS`) as a configuration
    (``{"Class": {"trait": value}}``, the form of a ``voila.json``), its kernels' environment
    included where Voila starts them with one (a pool's ``default_env_variables``).

    Raises
    ------
    ValueError
        If ``kind`` is not one of :data:`KINDS`.
    """
    nested: dict[str, dict[str, Any]] = {}
    for name, value in _column(TABLE, kind).items():
        section, trait = name.split(".", 1)
        nested.setdefault(section, {})[trait] = value
    if kernel_env(kind) and "VoilaKernelManager" in nested:
        nested["VoilaKernelManager"]["default_env_variables"] = kernel_env(kind)
    return nested


def flags(kind: str) -> tuple[str, ...]:
    """The settings of a server of ``kind`` (one of :data:`KINDS`) as command-line options
    (``--Class.trait=value``, a list's once for each of its items). The kernels' environment is
    not among them (:func:`kernel_env`).

    Raises
    ------
    ValueError
        If ``kind`` is not one of :data:`KINDS`, or one of its settings is a mapping.
    """
    out = []
    for name, value in _column(TABLE, kind).items():
        if isinstance(value, dict):
            raise ValueError(f"{name} of kind {kind!r} is not a command-line value: use config({kind!r})")
        out.extend(f"--{name}={item}" for item in (value if isinstance(value, list) else [value]))
    return tuple(out)


def configure(c, kind: str) -> None:
    """Set the settings of a server of ``kind`` (one of :data:`KINDS`) on the traitlets
    configuration ``c`` (``get_config()`` in a ``voila.py`` or a hub's configuration file)."""
    for section, traits in config(kind).items():
        for trait, value in traits.items():
            setattr(c[section], trait, value)


#: the command-line options of a personal server (``make app``)
VOILA_FLAGS = flags("app")


def main(argv: list[str] | None = None) -> int:
    """``python -m gearlab.serving.settings --flags KIND`` prints the options of a server of that
    kind, one line, for a shell; ``--json KIND`` its configuration."""
    parser = argparse.ArgumentParser(prog="python -m gearlab.serving.settings", description=main.__doc__)
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--flags", choices=KINDS, metavar="KIND", help=f"one of {', '.join(KINDS)}")
    which.add_argument("--json", choices=KINDS, metavar="KIND", help=f"one of {', '.join(KINDS)}")
    args = parser.parse_args(argv)
    if args.flags:
        import shlex
        print(" ".join(shlex.quote(f) for f in flags(args.flags)))
    else:
        print(json.dumps(config(args.json), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
