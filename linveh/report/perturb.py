"""Inputs moved by a few ulps: does the written report depend on the last bits of a float?

Another CPU or BLAS kernel changes linveh's results by round-off (relative 1e-16..1e-13 for direct linear
algebra). :func:`perturbed_inputs` makes such a change on one machine: inside it, every input value of the
deterministic sections is multiplied by ``1 + rel * u`` (``u`` in [-1, 1], fixed per value):

* every vehicle parameter value where it becomes a number of a model, :meth:`Vehicle.matrices
  <linveh.vehicles.registry.Vehicle.matrices>` (the one door of parameter values into M, K, C, S, T and
  the outputs of every vehicle, shipped or described), ``u`` from a hash of (vehicle, parameter);
* every elevation of the seed's digitized profiles, where :func:`linveh.terrain.profile.seed_profile`
  parses them (``parse_profile_csv``), ``u`` from a stream seeded by the file name.

The seed's printed values (``linveh.data.seed_values``) and the report's constants are exact decimals on
every machine and stay as they are. A value gets the same perturbation every time it is read.
:func:`build_perturbed` builds sections so in a fresh process (nothing cached from unperturbed work)
and returns them with the :class:`PerturbationLog`. ``tests/test_report_reproducible.py`` checks that the
written tables and text of the deterministic sections are byte-identical to the committed report.
"""

from __future__ import annotations

import contextlib
import hashlib
import multiprocessing as mp
import zlib
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from linveh.report import build_sections
from linveh.vehicles.registry import Vehicle

__all__ = ["perturbed_inputs", "build_perturbed", "PerturbationLog", "DEFAULT_REL"]

#: Relative size of the perturbation (~450 ulps of a double: more than a BLAS kernel changes).
DEFAULT_REL = 1e-13


@dataclass
class PerturbationLog:
    """What :func:`perturbed_inputs` changed: distinct parameters (``"vehicle:name"``) and profile points."""

    rel: float
    parameters: set = field(default_factory=set)
    profile_points: dict = field(default_factory=dict)

    @property
    def n_values(self) -> int:
        """Number of distinct input values perturbed (parameters + profile elevations)."""
        return len(self.parameters) + sum(self.profile_points.values())


def _u(key: str, seed: int) -> float:
    """A fixed number in [-1, 1] for ``key`` (SHA-256, so the same in every process and machine)."""
    h = hashlib.sha256(f"{seed}:{key}".encode()).digest()
    return int.from_bytes(h[:8], "little") / 2.0 ** 63 - 1.0


@contextlib.contextmanager
def perturbed_inputs(rel=DEFAULT_REL, seed=0):
    """Within the block, vehicle parameters and seed profile elevations are moved by up to ``rel`` (relative).

    Parameters
    ----------
    rel : float
        Largest relative change of a value (default :data:`DEFAULT_REL`).
    seed : int
        Chooses the perturbations (each value's sign and size).

    Yields
    ------
    PerturbationLog
        Filled while the block runs.

    Notes
    -----
    Patches the two input doors in this process only (worker processes of ``linveh report --jobs N``
    do not see it: build with :func:`linveh.report.build_sections`). Results cached before the block
    (e.g. the modal frequency model of a default vehicle) are not rebuilt: use a fresh process
    (:func:`build_perturbed`).
    """
    from linveh.terrain import profile as profile_mod
    log = PerturbationLog(rel=float(rel))
    orig_matrices, orig_parse = Vehicle.matrices, profile_mod.parse_profile_csv

    def matrices(self, values):
        moved = {}
        for k, v in values.items():
            if isinstance(v, (float, np.floating)) and v != 0.0:
                log.parameters.add(f"{self._name}:{k}")
                v = float(v) * (1.0 + rel * _u(f"{self._name}:{k}", seed))
            moved[k] = v
        return orig_matrices(self, moved)

    def parse_profile_csv(text, fname="<csv>"):
        x, z, flags = orig_parse(text, fname)
        u = np.random.default_rng([seed, zlib.crc32(str(fname).encode())]).uniform(-1.0, 1.0, z.size)
        log.profile_points[str(fname)] = int(np.count_nonzero(z))
        return x, z * (1.0 + rel * u), flags

    Vehicle.matrices = matrices
    profile_mod.parse_profile_csv = parse_profile_csv
    try:
        yield log
    finally:
        Vehicle.matrices = orig_matrices
        profile_mod.parse_profile_csv = orig_parse


def _build_in_child(sections, outdir, rel, seed, quick):
    if rel is None:
        return build_sections(sections, outdir, quick=quick), None
    with perturbed_inputs(rel, seed) as log:
        built = build_sections(sections, outdir, quick=quick)
    return built, log


def build_perturbed(sections, outdir, rel=DEFAULT_REL, seed=0, quick=False):
    """Build ``sections`` under :func:`perturbed_inputs` in a fresh (spawned) process.

    Parameters
    ----------
    sections : list of str
        Section names (:data:`linveh.report.SECTIONS`).
    outdir : path
        Existing folder for the sections' figures.
    rel, seed : float, int
        As :func:`perturbed_inputs`; ``rel=None`` builds unperturbed (also in a fresh process).
    quick : bool
        Shorter simulations.

    Returns
    -------
    (list of Section, PerturbationLog or None)
    """
    with ProcessPoolExecutor(max_workers=1, mp_context=mp.get_context("spawn")) as pool:
        return pool.submit(_build_in_child, list(sections), str(outdir), rel, seed, quick).result()
