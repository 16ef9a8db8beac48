"""Stepwise selection (linveh/workbench/selection.py) on stand-in fits with known scores.

The diagnosis tests exercise the selection through real fits (slow); these check its rules
directly: the acceptance rule's two conditions and their edges, forward steps with refits, the
confirmation of trials by exact held-out scores, the backward check (a hypothesis masked by a later
one is dropped and never re-enters), the step table, ``max_selected`` and failed fits.
"""

import math
from dataclasses import dataclass

import pytest

from linveh.workbench.selection import MAX_CONFIRM, acceptance, stepwise

MARGIN = 0.1


@dataclass
class Fit:
    """What stepwise reads of a CandidateResult."""
    new: object
    effects: tuple
    score: float
    heldout_error: float
    error: float
    exact: bool = False

    @property
    def effect(self):
        """The hypothesis this trial adds (``CandidateResult.effect``: ties are ordered by it)."""
        return str(self.new)


class World:
    """Scores of hypothesis sets: S(set) = √(base² − Σ explained²), floored at ``floor``.

    ``explained``: what each hypothesis explains alone; ``table``: {frozenset: S} overriding the formula
    for some sets; ``stuck``: {h: value}: h's fit alone ends at that score, held-out and in-sample error
    (a local optimum; its exact confirmation gives S). ``linearized``: factor on the linearized held-out
    score of a trial (the exact score is S); ``error_factor``: in-sample error = factor × S.
    """

    def __init__(self, base, explained, floor=0.3, table=None, stuck=None, linearized=None, error_factor=0.9,
                 fail=()):
        self.base, self.explained, self.floor = base, explained, floor
        self.table, self.stuck, self.linearized = table or {}, stuck or {}, linearized or {}
        self.error_factor, self.fail = error_factor, set(fail)
        self.calls, self.warm = [], []

    def S(self, names):
        if frozenset(names) in self.table:
            return self.table[frozenset(names)]
        ex = sum(self.explained[h] ** 2 for h in names)
        return math.sqrt(max(self.base ** 2 - ex, self.floor ** 2))

    def fit(self, names, new):
        s = self.S(names)
        lin = self.linearized.get(new, 1.0) if new is not None else 1.0
        return Fit(new, tuple(names), s * lin, s * lin, self.error_factor * s)

    def singles(self):
        return [Fit(h, (h,), *(3 * [self.stuck[h]])) if h in self.stuck else self.fit([h], h) for h in self.explained]

    def fit_on_top(self, names, current):
        self.calls.append(tuple(names))
        self.warm.append(None if current is None else current.effects)
        if names and names[-1] in self.fail:
            raise ValueError(f"{names[-1]} did not converge")
        new = names[-1] if current is not None and names and names[-1] not in current.effects else None
        return self.fit(names, new)

    def confirm(self, r):
        s = self.S(r.effects)
        return Fit(r.new, r.effects, s, s, r.error, exact=True)

    def run(self, sigma_n=0.2, max_selected=3, **kw):
        notes = []
        out = stepwise(self.singles(), self.fit_on_top, self.confirm, self.base, sigma_n, MARGIN, max_selected,
                       say=notes.append, **kw)
        return out + (notes,)


# ----------------------------------------------------------------------------- the acceptance rule
def test_acceptance_needs_both_the_margin_and_the_noise_floor():
    ok, why = acceptance(2.0, 1.0, 0.5, 0.1)
    assert ok and "score falls 50.0% (>= 10%)" in why and "explains 1.732 dB > noise floor 0.500 dB" in why
    ok, why = acceptance(2.0, 1.85, 0.1, 0.1)                      # falls 7.5 %: below the margin
    assert not ok and "(< 10%)" in why
    ok, why = acceptance(2.0, 1.0, 1.8, 0.1)                       # explains √3 = 1.73 dB < σ_n
    assert not ok and "<= noise floor 1.800 dB" in why
    ok, why = acceptance(3.0, 1.0, 2.5, 0.1)                       # explains √(9 − 1) = 2.83 dB
    assert ok and "explains 2.828 dB > noise floor 2.500 dB" in why
    ok, why = acceptance(2.0, 1.0, None, 0.1)                      # no noise floor: the margin alone
    assert ok and why == "score falls 50.0% (>= 10%)"
    assert acceptance(0.0, 0.0, 0.1, 0.1) == (False, "zero discrepancy before: nothing to explain")
    assert acceptance(-1.0, -2.0, None, 0.1)[0] is False


def test_acceptance_edges():
    assert acceptance(2.0, 1.5, None, 0.25)[0]                     # a fall of exactly the margin passes
    assert not acceptance(2.0, 1.5 + 1e-9, None, 0.25)[0]
    explained = math.sqrt(2.0 ** 2 - 1.5 ** 2)
    assert not acceptance(2.0, 1.5, explained, 0.25)[0]            # explaining exactly σ_n does not
    assert acceptance(2.0, 1.5, explained * (1 - 1e-9), 0.25)[0]
    assert acceptance(2.0, 2.5, None, -1.0)[0]                     # a worse score, a negative margin: explains 0
    assert not acceptance(2.0, 2.5, 0.0, -1.0)[0]                  # ... which is not > a zero noise floor
    assert acceptance(2.0, 1.0, 0.5, 0.1)[0] is True and isinstance(acceptance(2.0, 1.0, 0.5, 0.1)[0], bool)


# ----------------------------------------------------------------------------- forward selection
def test_forward_selection_finds_the_causes_in_order_and_stops_at_noise():
    w = World(3.0, {"A": 2.5, "B": 1.2, "C": 0.1, "D": 0.05})
    selected, current, steps, history, notes = w.run()
    assert selected == ["A", "B"]
    assert current.effects == ("A", "B") and current.exact
    assert current.score == pytest.approx(w.S(["A", "B"]), rel=1e-12)
    adds = [s for s in steps if s["action"] == "add"]
    assert [(s["step"], s["candidate"], s["accepted"]) for s in adds] == [(1, "A", True), (2, "B", True),
                                                                          (3, "C", False)]
    assert adds[0]["score_before"] == 3.0 and adds[0]["score_after"] == pytest.approx(w.S(["A"]))
    assert adds[1]["score_before"] == adds[0]["score_after"]
    for s in adds:
        scores = [t["score"] for t in s["trials"]]
        assert scores == sorted(scores)                            # the step table is ranked
    assert [t["hypothesis"] for t in adds[0]["trials"]] == ["A", "B", "C", "D"]
    assert adds[0]["trials"][0]["heldout"] == "exact" and adds[0]["trials"][0]["set"] == ["A"]
    assert {"hypothesis", "set", "heldout_error", "score", "error"} <= set(adds[0]["trials"][1])
    # step 2 refits every remaining hypothesis on top of A (all selected parameters jointly)
    assert set(adds[1]["trials"][i]["hypothesis"] for i in range(3)) == {"B", "C", "D"}
    assert ("A", "B") in w.calls and ("A", "C") in w.calls and ("A", "D") in w.calls
    assert [(st, win.new) for st, win, _ in history] == [(1, "A"), (2, "B")]
    assert {t.new for t in history[0][2]} == {"B", "C", "D"}
    assert any(n.startswith("step 1: best A score") and "accepted" in n for n in notes)
    assert any(n.startswith("step 3: best C") and "rejected" in n for n in notes)


def test_nothing_selected_when_no_hypothesis_passes():
    w = World(1.0, {"A": 0.2, "B": 0.1}, floor=0.1)
    selected, current, steps, history, notes = w.run(sigma_n=0.5)
    assert selected == [] and current is None and history == []
    assert len(steps) == 1 and steps[0]["accepted"] is False and steps[0]["candidate"] == "A"


def test_max_selected_stops_the_forward_steps():
    w = World(3.0, {"A": 2.0, "B": 1.5, "C": 1.2})
    selected, _, steps, _, _ = w.run(max_selected=2)
    assert selected == ["A", "B"] and all(s["candidate"] != "C" for s in steps if s["action"] == "add")
    selected, _, steps, _, _ = w.run(max_selected=1)
    assert selected == ["A"] and len(steps) == 1
    assert w.run(max_selected=0)[0] == []


# ----------------------------------------------------------------------------- exact confirmation
def test_a_trial_the_linearized_score_overstates_is_confirmed_and_can_win():
    # B's linearized held-out is 40 % too high (a strongly nonlinear fit): ranked behind A, but its
    # in-sample error is below A's exact score, so it is confirmed exactly, and wins
    w = World(3.0, {"A": 2.0, "B": 2.4, "C": 0.2}, linearized={"B": 1.4})
    selected, _, steps, _, _ = w.run(max_selected=1)
    assert selected == ["B"]
    t = {r["hypothesis"]: r for r in steps[0]["trials"]}
    assert t["B"]["heldout"] == "exact" and t["A"]["heldout"] == "exact" and "heldout" not in t["C"]
    assert t["B"]["score"] == pytest.approx(w.S(["B"]))


def test_at_most_max_confirm_trials_besides_the_best_are_confirmed():
    names = [f"H{i}" for i in range(MAX_CONFIRM + 3)]
    w = World(3.0, {h: 1.5 + 0.01 * i for i, h in enumerate(names)}, linearized={h: 1.5 for h in names[:-1]})
    confirmed = []
    real = w.confirm
    w.confirm = lambda r: confirmed.append(r.new) or real(r)
    w.run(max_selected=1)
    assert len(confirmed) == 1 + MAX_CONFIRM


def test_a_trial_whose_bound_cannot_pass_is_not_confirmed():
    # C's in-sample error is below the best's score but could not pass the acceptance rule: not confirmed
    w = World(3.0, {"A": 2.0, "C": 0.5}, linearized={"C": 0.1}, error_factor=0.99)
    confirmed = []
    real = w.confirm
    w.confirm = lambda r: confirmed.append(r.new) or real(r)
    w.run(sigma_n=2.9, max_selected=1)
    assert confirmed == ["C"]                   # C ranks first (linearized), A is not worth confirming


# ----------------------------------------------------------------------------- backward check
def test_a_hypothesis_masked_by_a_later_one_is_dropped_and_never_reenters():
    # X is a stand-in for Y: selected first (Y's fit alone is stuck), then Y on top explains what X did
    # and more; without X the score hardly changes (2 % < the margin), so X is dropped
    w = World(3.0, {"X": 2.2, "Y": 2.5, "Z": 0.5}, stuck={"Y": 2.9},
              table={frozenset("XY"): 1.0, frozenset("Y"): 1.02, frozenset("XYZ"): 0.95, frozenset("YZ"): 0.96})
    selected, current, steps, history, notes = w.run(sigma_n=0.2)
    assert selected == ["Y"] and steps[0]["candidate"] == "X" and steps[1]["candidate"] == "Y"
    drops = [s for s in steps if s["action"] == "drop"]
    assert drops and drops[0]["candidate"] == "X" and drops[0]["accepted"] is True
    assert drops[0]["why"].startswith("dropped: adding it back to the others, the score falls")
    assert drops[0]["trials"][0]["hypothesis"] == "without X"
    assert any("dropped X" in n for n in notes)
    later = [s for s in steps if s["action"] == "add" and s["step"] > drops[0]["step"]]
    assert all(t["hypothesis"] != "X" for s in later for t in s["trials"])
    assert current.effects == tuple(selected)


def test_a_hypothesis_still_needed_is_kept():
    w = World(3.0, {"A": 2.0, "B": 1.5})
    _, _, steps, _, _ = w.run()
    drops = [s for s in steps if s["action"] == "drop"]
    assert [(d["candidate"], d["accepted"]) for d in drops] == [("A", False)]
    assert drops[0]["why"].startswith("kept: adding it back")
    assert drops[0]["score_after"] == pytest.approx(w.S(["B"]))
    # every refit starts from the current selection's fit (a warm start), the backward check's too
    i = w.calls.index(("B",))
    assert w.warm[i] == ("A", "B")


# ----------------------------------------------------------------------------- failed fits, fit_many
def test_a_failed_fit_on_top_is_skipped_and_said():
    w = World(3.0, {"A": 2.5, "B": 1.2, "C": 1.0}, fail={"B"})
    selected, _, _, _, notes = w.run()
    assert selected == ["A", "C"]
    assert "step 2: B on top failed (B did not converge)" in notes


def test_fit_many_gives_the_serial_result_and_its_exceptions_are_skipped():
    w = World(3.0, {"A": 2.5, "B": 1.2, "C": 1.0})
    serial = w.run()[:3]
    w2 = World(3.0, {"A": 2.5, "B": 1.2, "C": 1.0})
    batches = []

    def fit_many(sets, current):
        batches.append([tuple(s) for s in sets])
        return [w2.fit_on_top(s, current) for s in sets]
    assert w2.run(fit_many=fit_many)[:3] == serial
    assert batches[0] == [("A", "B"), ("A", "C")]
    w3 = World(3.0, {"A": 2.5, "B": 1.2, "C": 1.0})

    def fit_many_failing(sets, current):
        return [ArithmeticError("overflow") if s[-1] == "B" else w3.fit_on_top(s, current) for s in sets]
    selected, _, _, _, notes = w3.run(fit_many=fit_many_failing)
    assert selected == ["A", "C"] and "step 2: B on top failed (overflow)" in notes
    w4 = World(3.0, {"A": 2.5, "B": 1.2})
    with pytest.raises(KeyError):                              # anything else is not a failed fit: raised
        w4.run(fit_many=lambda sets, cur: [KeyError("bug") for _ in sets])
