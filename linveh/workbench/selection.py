"""Stepwise selection of hypotheses: forward with refits of every remaining one, backward check.

Step 1 tries every hypothesis alone on the base model. At every later step, *every* remaining
hypothesis is fitted on top of the current selection, all selected parameters refitted
jointly (a hypothesis masked by the first one — friction under envelopment — is found only so:
alone it may not improve anything). The trials of a step are ranked by their held-out score
(the linearized held-out of :mod:`linveh.workbench.fitting`); the best is refitted with exact
held-out folds — and so is every other trial whose in-sample error (with the penalty) is below that
exact score and could pass the acceptance rule, since it could still win on exact folds (at most
:data:`MAX_CONFIRM` of them) — and the
best exact score is accepted when the acceptance rule holds (:func:`acceptance`):

* its score falls by at least the margin (10 %) of the current score, and
* the part it explains, √(S_cur² − S_new²), exceeds the noise floor σ_n.

After each addition, a **backward check**: each earlier selected hypothesis is removed in turn
(the others refitted jointly); if the acceptance rule would not add it back to that smaller
selection (its removal no longer worsens the held-out score by the rule), it is dropped, and it
does not re-enter later (no cycles). The step table records every trial: hypothesis, held-out
error, score, accepted or not, and why.
"""

from __future__ import annotations

import math

__all__ = ["acceptance", "stepwise", "score_key", "MAX_CONFIRM", "SCORE_DIGITS"]

#: At most this many trials besides the best are confirmed by exact held-out folds at a step.
MAX_CONFIRM = 3

#: Scores are ordered at this many significant digits, ties by name (:func:`score_key`).
SCORE_DIGITS = 9


def score_key(score, name):
    """Sort key of a hypothesis: its score at :data:`SCORE_DIGITS` significant digits, then its name.

    Hypotheses that change nothing (an effect fitted to "off") tie with each other at the baseline's
    score up to round-off, which differs between BLAS kernels; compared at 9 digits (far below what the
    fits resolve, far above round-off) they are ordered by name, on every machine alike.
    """
    s = float(score)
    return (float(f"{s:.{SCORE_DIGITS}g}") if math.isfinite(s) else s, str(name))


def acceptance(score_before, score_after, sigma_n, margin):
    """The acceptance rule (module docstring). Returns ``(accepted, why)``."""
    if score_before <= 0:
        return False, "zero discrepancy before: nothing to explain"
    drop = score_before - score_after
    rel_ok = drop >= margin * score_before
    explained = math.sqrt(max(score_before ** 2 - score_after ** 2, 0.0))
    nf_ok = sigma_n is None or explained > sigma_n
    why = [f"score falls {drop / score_before:.1%} ({'>=' if rel_ok else '<'} {margin:.0%})"]
    if sigma_n is not None:
        why.append(f"explains {explained:.3f} dB {'>' if nf_ok else '<='} noise floor {sigma_n:.3f} dB")
    return bool(rel_ok and nf_ok), "; ".join(why)


def _row(r, label=None):
    return {"hypothesis": label or r.new, "set": list(r.effects), "heldout_error": r.heldout_error,
            "score": r.score, "error": r.error}


def stepwise(singles, fit_on_top, confirm, base_score, sigma_n, margin, max_selected, say=lambda m: None,
             fit_many=None):
    """Forward selection with full refits and a backward check (module docstring).

    Parameters
    ----------
    singles : list of CandidateResult
        Every hypothesis fitted alone (step 1's trials); ``r.new`` is its name.
    fit_on_top : callable
        ``(names, current) -> CandidateResult`` fitting the hypotheses ``names`` jointly, warm-started
        at the result ``current`` (or None); ``.new`` set to the added name (None for a removal).
    confirm : callable
        ``CandidateResult -> CandidateResult`` with the exact held-out score.
    base_score : float
        The base model's score (its D).
    sigma_n : float or None
    margin : float
    max_selected : int
    say : callable
        Progress messages.
    fit_many : callable, optional
        ``(list of names, current) -> list`` of what ``fit_on_top`` gives for each (or the exception it
        raised), e.g. computed in worker processes; None: ``fit_on_top`` one after the other.

    Returns
    -------
    selected : list of str
    current : CandidateResult or None
        The final selection's fit (None: nothing selected).
    steps : list of dict
        ``step, action`` ("add" | "drop"), ``candidate``, ``score_before``, ``score_after``,
        ``accepted``, ``why`` and ``trials`` (list of ``hypothesis, set, heldout_error, score,
        error``).
    history : list of (step, winner, trials)
        The fits of each accepted step (for the alternatives).
    """
    selected, dropped, steps, history = [], set(), [], []
    current, cur_score = None, base_score
    trials = list(singles)
    step = 0
    while trials and len(selected) < max_selected:
        step += 1
        trials.sort(key=lambda r: score_key(r.score, r.effect))
        best = confirm(trials[0])
        confirmed = {0: best}
        # the linearized held-out can overstate the error of a strongly nonlinear fit (bump stops): any trial
        # whose in-sample error (with the penalty) is below the confirmed best score could still beat it on
        # exact held-out folds (held-out >= in-sample), so it is confirmed too (at most MAX_CONFIRM more)
        for i, t in enumerate(trials[1:], 1):
            if len(confirmed) > MAX_CONFIRM:
                break
            pen = t.score / t.heldout_error if t.heldout_error > 0 else 1.0
            # only a trial whose lower bound could also pass the acceptance rule can change the step's outcome
            if t.error * pen < best.score and acceptance(cur_score, t.error * pen, sigma_n, margin)[0]:
                c = confirm(t)
                confirmed[i] = c
                if c.score < best.score:
                    best = c
        ok, why = acceptance(cur_score, best.score, sigma_n, margin)
        rows = [_row(t) for t in trials]
        for i, c in confirmed.items():
            rows[i].update(score=c.score, heldout_error=c.heldout_error, heldout="exact")
        rows.sort(key=lambda r: score_key(r["score"], r["hypothesis"]))
        steps.append({"step": step, "action": "add", "candidate": best.new, "score_before": cur_score,
                      "score_after": best.score, "accepted": ok, "why": why, "trials": rows})
        say(f"step {step}: best {best.new} score {best.score:.3f} dB ({'accepted' if ok else 'rejected'}: {why})")
        if not ok:
            break
        history.append((step, best, [confirmed.get(i, t) for i, t in enumerate(trials) if t.new != best.new]))
        selected.append(best.new)
        current, cur_score = best, best.score
        # backward check
        for g in list(selected[:-1]):
            rest = [x for x in selected if x != g]
            r = confirm(fit_on_top(rest, current))
            keep, why_b = acceptance(r.score, cur_score, sigma_n, margin)
            steps.append({"step": step, "action": "drop", "candidate": g, "score_before": cur_score,
                          "score_after": r.score, "accepted": not keep,
                          "why": ("kept" if keep else "dropped") + ": adding it back to the others, "
                                 + why_b.replace("score falls", "the score falls"),
                          "trials": [_row(r, f"without {g}")]})
            if not keep:
                say(f"step {step}: dropped {g} (score without it {r.score:.3f} dB)")
                selected.remove(g)
                dropped.add(g)
                current, cur_score = r, r.score
        if len(selected) >= max_selected:
            break
        remaining = [t.new for t in singles if t.new not in selected and t.new not in dropped]
        trials = []
        many = fit_many([selected + [h] for h in remaining], current) if fit_many is not None else None
        for j, h in enumerate(remaining):
            try:
                r = many[j] if many is not None else fit_on_top(selected + [h], current)
                if isinstance(r, BaseException):
                    raise r
                trials.append(r)
            except (ValueError, ArithmeticError) as err:
                say(f"step {step + 1}: {h} on top failed ({err})")
    return selected, current, steps, history
