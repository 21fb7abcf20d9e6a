"""Imported by the local process pools' forkserver alone (see :mod:`gearlab.parallel`): it loads
gearlab's compiled kernels there once, so that every worker forked from it starts with them."""

from .simulate import warmup

warmup()
