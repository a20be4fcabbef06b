"""Strategies written in Python that ship with the module: templates to copy, and the reference
the tests and bench/python_bench.py hold against the built-in strategies."""

import numpy as _np

from . import DeliberativePlanner


class NearestFrontier(DeliberativePlanner):
    """nearest frontier (Yamauchi 1997) in Python: the rule of the built-in nearest-frontier"""

    def choose_goal(self, view):
        reps = view.representatives
        if len(reps) == 0:
            return None
        costs = view.path_costs().ravel()
        if not _np.isfinite(costs[reps]).any():
            return None  # no reachable target: the team's exploration ends
        # the built-in one settles cells in (cost, index) order and takes the first representative
        best = min(reps, key=lambda c: (costs[c], c))
        return {"cell": int(best), "score": float(costs[best]), "terms": {"cost": float(costs[best])}}
