"""The strict CSV reader, at its old place: it is :mod:`linveh.csvread` (below terrain and shake, which read
CSV files too; this module re-exports its public names)."""

from linveh.csvread import *  # noqa: F401,F403  (the public names, listed in linveh.csvread.__all__)
from linveh.csvread import __all__  # noqa: F401
