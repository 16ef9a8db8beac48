"""Studies: parameter sweeps, Monte Carlo and measurement campaigns, serially or on Dask.

``run_study(spec, client=None, out=None)`` runs a declarative study (what varies,
what to compute) and returns a tidy table, one row per case and output quantity
(``.to_frame()`` for pandas); ``diagnose_many(set_dirs)`` diagnoses a campaign of
measurement sets and summarizes it.

Modules (one concept each): ``spec`` (the description and its validation),
``sampling`` (grid, list, Latin hypercube, per-case seeds), ``outputs`` (what a case
computes), ``runner`` (where it runs: serial, local worker processes, a Dask
cluster), ``results`` (the table, the streaming file writer and resume),
``campaign`` (``diagnose_many`` and the campaign summary).
"""

from .campaign import Campaign, diagnose_many, summarize
from .results import StudyResult
from .runner import TextProgress, dask_available, run_study
from .sampling import Case, case_seed, cases
from .spec import OUTPUT_KINDS, SpecError, StudySpec, load_spec

__all__ = ["OUTPUT_KINDS", "Campaign", "Case", "SpecError", "StudyResult", "StudySpec", "TextProgress",
           "case_seed", "cases", "dask_available", "diagnose_many", "load_spec", "run_study", "summarize"]
