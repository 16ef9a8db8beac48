"""Measurement campaigns: every set diagnosed (``diagnose_many``) and the campaign summary.

A campaign is tens to hundreds of measurement sets of one test programme. Each set is
diagnosed by :func:`linveh.diagnose` (serially, on local worker processes or on a Dask
cluster, as :func:`linveh.study.run_study`); only the diagnoses' dictionaries
(``Diagnosis.to_dict()``) come back. :func:`summarize` then answers:

* **Selection** — how often each hypothesis (effect) is selected, and how often each
  selected combination (``"none"``: the base model suffices).
* **Agreement of the fitted parameters** — for every ``<effect>.<param>`` fitted in at
  least one set: the number of sets, mean, standard deviation, median, the empirical
  2.5–97.5 % range across sets, and the 95 % confidence interval of the mean
  (Student t, n − 1 degrees of freedom).
* **Sets that disagree** — a set whose selection differs from the campaign's most
  common selection, or whose fitted parameter (or final held-out error) lies more than
  3.5 robust standard deviations from the campaign median (robust z = 0.6745·|x −
  median| / MAD, Iglewicz & Hoaglin; needs ≥ 3 sets with the value).
"""

from __future__ import annotations

import math
import time
from collections import Counter
from pathlib import Path

import numpy as np

from .runner import (
    TextProgress,
    close_all,
    execute,
    resolve_client,
    single_thread_blas,
    where_label,
)

__all__ = ["ROBUST_Z", "Campaign", "diagnose_many", "summarize"]

#: Robust z above which a set's value disagrees with the campaign.
ROBUST_Z = 3.5


def diagnose_sets(batch, candidates=None):
    """Diagnose a batch of set folders (the task of a worker): ``[(set, dict or None, error)]``."""
    from linveh import diagnose
    out = []
    with single_thread_blas():
        for path in batch:
            try:
                out.append((path, diagnose(path, candidates=candidates, progress=False).to_dict(), ""))
            except Exception as e:                   # recorded for the set, the campaign goes on
                out.append((path, None, f"{type(e).__name__}: {' '.join(str(e).split())[:400]}"))
    return out


def _run_diagnoses(candidates, batch):
    """The worker task (``execute`` passes the batch last)."""
    return diagnose_sets(batch, candidates)


def diagnose_many(set_dirs, client=None, candidates=None, progress=None, n_workers=None):
    """Diagnose every measurement set of a campaign and summarize.

    Parameters
    ----------
    set_dirs : iterable of path
        Measurement-set folders (each with ``manifest.json``).
    client : None, "serial", dask.distributed.Client or str
        Where to run, as in :func:`linveh.study.run_study` (None: local worker processes).
    candidates : list of str, optional
        Effect names to try (default: every applicable effect).
    progress : callable or bool, optional
        ``progress(done, total, elapsed_s)``; True: a bar on stderr.
    n_workers : int, optional
        Worker processes of the default local cluster.

    Returns
    -------
    Campaign
    """
    dirs = [str(d) for d in set_dirs]
    if not dirs:
        raise ValueError("set_dirs: expected at least one measurement-set folder")
    missing = [d for d in dirs if not (Path(d) / "manifest.json").is_file()]
    if missing:
        raise FileNotFoundError(f"set_dirs: no manifest.json in {', '.join(missing[:5])}"
                                + (f" (and {len(missing) - 5} more)" if len(missing) > 5 else ""))
    if len(set(dirs)) != len(dirs):
        dup = [d for d, n in Counter(dirs).items() if n > 1]
        raise ValueError(f"set_dirs: each set once, got {dup[0]} {Counter(dirs)[dup[0]]} times")
    if progress is True:
        progress = TextProgress(unit="sets")
    t0 = time.perf_counter()
    notes = []
    results = {}
    mode, cl, closers = resolve_client(client, n_workers, len(dirs), notes)

    def on_done(done):
        for path, d, err in done:
            results[path] = (d, err)

    def tick():
        if progress:
            progress(len(results), len(dirs), time.perf_counter() - t0)

    try:
        tick()
        where = where_label(client, cl)
        if mode == "serial":
            for d in dirs:
                on_done(diagnose_sets([d], candidates))
                tick()
        else:
            execute(_run_diagnoses, ([d] for d in dirs), cl, on_done,
                    lambda b, e: [(p, None, f"{type(e).__name__}: {e}") for p in b], tick, candidates)
    finally:
        close_all(closers)
    diagnoses = {d: results[d][0] for d in dirs if results[d][0] is not None}
    errors = {d: results[d][1] for d in dirs if results[d][0] is None}
    return Campaign(diagnoses=diagnoses, errors=errors, summary=summarize(diagnoses),
                    elapsed_s=time.perf_counter() - t0, where=where, notes=notes)


def _selection_label(sel):
    return "+".join(sel) if sel else "none"


def _robust_outliers(values):
    """Keys of ``values`` (key -> x) with robust z > ROBUST_Z, with their z; {} below 3 values."""
    if len(values) < 3:
        return {}
    x = np.array(list(values.values()), float)
    med = float(np.median(x))
    mad = float(np.median(np.abs(x - med)))
    scale = mad if mad > 0 else 1e-12 * max(1.0, abs(med))
    out = {}
    for k, v in values.items():
        z = 0.6745 * abs(v - med) / scale
        if z > ROBUST_Z and abs(v - med) > 1e-9 * max(1.0, abs(med)):
            out[k] = z
    return out


def _t95(dof):
    from scipy.stats import t
    return float(t.ppf(0.975, dof))


def summarize(diagnoses) -> dict:
    """The campaign summary of diagnoses (see the module docstring).

    Parameters
    ----------
    diagnoses : dict
        Set -> ``Diagnosis.to_dict()`` (keys ``selected``, ``final_params``,
        ``final_heldout_error``, ``vehicle``).

    Returns
    -------
    dict
        ``n_sets``, ``vehicles`` (counts), ``selection`` (effect -> count),
        ``combinations`` (label -> count), ``modal_selection``, ``parameters``
        (name -> n, mean, std, median, range_95, mean_ci_95, unit-less values as fitted),
        ``final_heldout_error_db`` (the same statistics), ``disagreeing`` (set -> reasons).
    """
    n = len(diagnoses)
    sel = Counter()
    combos = Counter()
    for d in diagnoses.values():
        sel.update(d.get("selected", []))
        combos[_selection_label(d.get("selected", []))] += 1
    modal = combos.most_common(1)[0][0] if combos else "none"
    params = {}
    for s, d in diagnoses.items():
        for name, v in (d.get("final_params") or {}).items():
            if v is not None and math.isfinite(float(v)):
                params.setdefault(name, {})[s] = float(v)
    errs = {s: float(d["final_heldout_error"]) for s, d in diagnoses.items()
            if d.get("final_heldout_error") is not None and math.isfinite(float(d["final_heldout_error"]))}

    def stats(values):
        x = np.array(list(values.values()), float)
        m = len(x)
        out = {"n": m, "mean": float(x.mean()), "median": float(np.median(x)),
               "std": float(x.std(ddof=1)) if m > 1 else math.nan,
               "min": float(x.min()), "max": float(x.max()),
               "range_95": [float(np.percentile(x, 2.5)), float(np.percentile(x, 97.5))]}
        if m > 1:
            h = _t95(m - 1) * out["std"] / math.sqrt(m)
            out["mean_ci_95"] = [out["mean"] - h, out["mean"] + h]
        else:
            out["mean_ci_95"] = [math.nan, math.nan]
        return out

    disagree = {}
    for s, d in diagnoses.items():
        lab = _selection_label(d.get("selected", []))
        if lab != modal:
            disagree.setdefault(s, []).append(f"selects {lab}, the campaign mostly {modal} "
                                              f"({combos[modal]} of {n} sets)")
    for name, vals in params.items():
        med = float(np.median(list(vals.values())))
        for s, z in _robust_outliers(vals).items():
            disagree.setdefault(s, []).append(f"{name} = {vals[s]:.4g} against the median {med:.4g} "
                                              f"(robust z {z:.1f})")
    med_e = float(np.median(list(errs.values()))) if errs else math.nan
    for s, z in _robust_outliers(errs).items():
        disagree.setdefault(s, []).append(f"final held-out error {errs[s]:.3f} dB against the median "
                                          f"{med_e:.3f} dB (robust z {z:.1f})")
    return {"n_sets": n,
            "vehicles": dict(Counter(d.get("vehicle", "?") for d in diagnoses.values())),
            "selection": dict(sel.most_common()),
            "combinations": dict(combos.most_common()),
            "modal_selection": modal,
            "parameters": {k: stats(v) for k, v in sorted(params.items())},
            "final_heldout_error_db": stats(errs) if errs else {},
            "disagreeing": disagree}


class Campaign:
    """The result of :func:`diagnose_many`.

    Attributes
    ----------
    diagnoses : dict
        Set folder -> ``Diagnosis.to_dict()`` (sets that were diagnosed).
    errors : dict
        Set folder -> ``"Type: message"`` (sets whose diagnosis raised).
    summary : dict
        :func:`summarize` of the diagnoses.
    elapsed_s : float
        Wall time, s.
    where : str
    notes : list of str
    """

    def __init__(self, diagnoses, errors, summary, elapsed_s=0.0, where="serial", notes=()):
        self.diagnoses, self.errors, self.summary = diagnoses, errors, summary
        self.elapsed_s, self.where, self.notes = elapsed_s, where, list(notes)

    def to_dict(self):
        """JSON-able: ``summary``, ``errors`` and the per-set diagnoses."""
        return {"summary": self.summary, "errors": self.errors, "diagnoses": self.diagnoses,
                "elapsed_s": round(self.elapsed_s, 3), "where": self.where, "notes": self.notes}

    def to_frame(self):
        """One row per set: set, vehicle, selected, final errors (dB), fitted parameters, error (pandas)."""
        import pandas as pd
        rows = []
        for s, d in self.diagnoses.items():
            rows.append({"set": s, "vehicle": d.get("vehicle"), "selected": _selection_label(d.get("selected", [])),
                         "baseline_error_db": d.get("baseline_error"), "final_error_db": d.get("final_error"),
                         "final_heldout_error_db": d.get("final_heldout_error"), "error": "",
                         **(d.get("final_params") or {})})
        rows += [{"set": s, "error": e} for s, e in self.errors.items()]
        return pd.DataFrame(rows)

    def report(self) -> str:
        """The summary as text (what ``linveh campaign`` prints)."""
        sm = self.summary
        n = sm["n_sets"]
        lines = [f"campaign: {n + len(self.errors)} sets, {n} diagnosed, {len(self.errors)} failed "
                 f"({self.elapsed_s:.1f} s, {self.where})"]
        if sm["vehicles"]:
            lines.append("vehicles: " + ", ".join(f"{v} {c}" for v, c in sm["vehicles"].items()))
        lines += ["", "selected hypotheses (sets selecting each):"]
        if sm["selection"]:
            lines += [f"  {name:<24} {c:>4} of {n}  ({c / n:.0%})" for name, c in sm["selection"].items()]
        else:
            lines.append("  none selected in any set")
        lines += ["", "selected combinations:"]
        lines += [f"  {name:<40} {c:>4}" for name, c in sm["combinations"].items()]
        if sm["parameters"]:
            lines += ["", "fitted parameters across sets:",
                      f"  {'parameter':<36} {'n':>3} {'median':>10} {'mean':>10} {'std':>10} "
                      f"{'2.5-97.5 % range':>23} {'95 % CI of mean':>23}"]
            for name, st in sm["parameters"].items():
                lines.append(f"  {name:<36} {st['n']:>3} {st['median']:>10.4g} {st['mean']:>10.4g} "
                             f"{st['std']:>10.4g} {_pair(st['range_95']):>23} {_pair(st['mean_ci_95']):>23}")
        e = sm.get("final_heldout_error_db") or {}
        if e:
            lines += ["", f"final held-out error D: median {e['median']:.3f} dB, range {e['min']:.3f}-"
                          f"{e['max']:.3f} dB"]
        lines += ["", "sets that disagree with the rest:"]
        if sm["disagreeing"]:
            for s, why in sm["disagreeing"].items():
                lines.append(f"  {s}: " + "; ".join(why))
        else:
            lines.append("  none")
        if self.errors:
            lines += ["", "failed sets:"] + [f"  {s}: {e}" for s, e in self.errors.items()]
        lines += [f"note: {x}" for x in self.notes]
        return "\n".join(lines)

    def __repr__(self):
        return f"Campaign(sets={self.summary['n_sets']}, failed={len(self.errors)}, where={self.where!r})"


def _pair(p):
    if not all(math.isfinite(v) for v in p):
        return "n/a"
    return f"[{p[0]:.4g}, {p[1]:.4g}]"
