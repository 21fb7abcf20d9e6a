"""In a kernel Voila serves, every error goes to the server's log and the page gets one line.

ipykernel sends a page what its kernel writes to ``sys.stderr`` and, through a pipe it puts in
place of file descriptor 2, what anything writes to the process's stderr (``sys.__stderr__``,
C code). Widget messages from the page reach Python through several doors, and each reports an
exception its own way:

* ipywidgets' message handler and callbacks (a value of the wrong type, a bad index, a raising
  ``on_click``) call ``get_ipython().showtraceback()``;
* the comm manager (a comm message or open it cannot take) logs to the ``Comm`` logger, which
  has no handler, so ``logging``'s last resort writes it to ``sys.stderr``;
* ``warnings.warn``, an exception in a thread or in a ``__del__`` write to ``sys.stderr``.

:func:`send_errors_to_server_log` gives the kernel's stderr descriptor back to the process's
own (the server's log), sends ``logging``, warnings and the thread and unraisable hooks there,
and makes IPython's tracebacks one line on the page naming the exception's type.
"""

from __future__ import annotations

import logging
import os
import sys
import threading
from typing import TextIO

__all__ = ["NOTICE", "send_errors_to_server_log"]

#: the line a page gets for an exception in its kernel
NOTICE = "⚠ something went wrong here ({name}); the details are in the server's log"

log = logging.getLogger("gearlab.served")


def _reclaim_stderr() -> TextIO:
    """Stop ipykernel forwarding file descriptor 2 to the page (as its ``OutStream.close``
    does: the watcher stops at the next byte, the saved descriptor goes back) and return a
    line-buffered text stream to it, the server's log."""
    out = sys.stderr
    if getattr(out, "_should_watch", False) and getattr(out, "_original_stdstream_copy", None) is not None:
        out._should_watch = False
        os.write(out._original_stdstream_fd, b"\0")            # wakes the watcher, which then stops
        out.watch_fd_thread.join(5)
        os.dup2(out._original_stdstream_copy, out._original_stdstream_fd)
    return open(os.dup(2), "w", buffering=1, encoding="utf-8", errors="replace")


def _reaches_page(stream) -> bool:
    """Whether a logging handler's stream is one ipykernel forwards to the page."""
    from ipykernel.iostream import OutStream
    if isinstance(stream, OutStream):
        return True
    try:
        return stream.fileno() == 1                             # stdout is still piped to the page
    except (AttributeError, OSError, ValueError):
        return False


def _route_logging(server: TextIO) -> None:
    """Every logger's handlers that write to the page write to ``server`` instead; a record
    no handler takes, and every warning, goes there too."""
    handler = logging.StreamHandler(server)
    handler.setFormatter(logging.Formatter("[%(levelname)1.1s %(asctime)s %(name)s] %(message)s"))
    loggers = [logging.getLogger(), *(x for x in logging.Logger.manager.loggerDict.values()
                                      if isinstance(x, logging.Logger))]
    for logger in loggers:
        for h in logger.handlers:
            if isinstance(h, logging.StreamHandler) and not isinstance(h, logging.FileHandler) \
                    and _reaches_page(h.stream):
                h.setStream(server)
    if not logging.getLogger().handlers:
        logging.getLogger().addHandler(handler)
    log.addHandler(handler)                 # this module's own records whatever the root does
    log.propagate = False
    logging.lastResort = handler            # its default writes to sys.stderr, the page
    logging.captureWarnings(True)           # warnings.warn → the py.warnings logger → server


def _route_hooks() -> None:
    """Exceptions in threads and in finalisers go to the log, not to ``sys.stderr``."""
    def thread_hook(args) -> None:
        if args.exc_type is not SystemExit:
            name = args.thread.name if args.thread is not None else "?"
            log.error("exception in thread %s", name, exc_info=(args.exc_type, args.exc_value, args.exc_traceback))

    def unraisable_hook(u) -> None:
        log.error("%s: %r", u.err_msg or "exception ignored in", u.object,
                  exc_info=(u.exc_type, u.exc_value, u.exc_traceback))
    threading.excepthook = thread_hook
    sys.unraisablehook = unraisable_hook


def send_errors_to_server_log(shell) -> None:
    """Make the IPython ``shell`` of a served kernel report every error in the server's log and
    send its page one line (:data:`NOTICE`); see the module doc. Calling it again changes
    nothing more.

    Parameters
    ----------
    shell : IPython.core.interactiveshell.InteractiveShell
        The kernel's shell.
    """
    if getattr(shell, "_gearlab_hardened", False):
        return
    server = _reclaim_stderr()
    _route_logging(server)
    _route_hooks()

    def showtraceback(exc_tuple=None, *_args, **_kwargs) -> None:
        # IPython's showtraceback may be given the exception (an Output widget's exit does);
        # showsyntaxerror's first argument is a file name
        kind, error, tb = exc_tuple if isinstance(exc_tuple, tuple) else sys.exc_info()
        log.error("exception in a served kernel", exc_info=(kind, error, tb) if kind is not None else None)
        print(NOTICE.format(name=kind.__name__ if kind is not None else "error"), file=sys.stderr)

    shell.showtraceback = showtraceback
    shell.showsyntaxerror = showtraceback
    shell._gearlab_hardened = True
