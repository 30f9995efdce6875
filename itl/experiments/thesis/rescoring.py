"""The ``f1=final`` reading of a finished results folder run under ``f1=first`` or ``f1=mean``, without rerunning.

The reading ``f1`` changes what a row's ``f1`` scores and nothing the agents do: every other column of
results.csv (in particular ``predicted`` and ``truth``, the last pointing or plan and the true referents) is
the same under every value.  The final F1 is the F1 of those two columns, so it is recomputed from them, and
``mean_f1`` is the running mean of the new ``f1`` per run and agent in task order — the rows a run under
``f1=final`` writes (the tests compare the two).  ``first`` and ``mean`` need the predictions at each
decision, which results.csv does not hold, so they are run.
"""

from __future__ import annotations

import pandas as pd

from itl.analysis.readings import check_a_referent
from itl.errors import ItlError
from itl.interaction.scoring import rearrangement_f1, running_mean, set_f1


def _objects(cell: object) -> list[str]:
    return str(cell).split()


def final_f1(row: pd.Series, a_referent: str = "set") -> float:
    """The F1 of a row's last pointing (dialogue: ``predicted``/``truth``) or plan (rearrangement and fruit:
    ``predicted_direct``/``predicted_landmarks`` against ``truth_direct``/``truth_landmarks``)."""
    if "predicted_direct" in row.index:
        return rearrangement_f1([_objects(row["predicted_direct"]), _objects(row["predicted_landmarks"])],
                                [_objects(row["truth_direct"]), _objects(row["truth_landmarks"])])
    if "predicted" not in row.index:
        raise ItlError("results.csv has neither predicted nor predicted_direct: cannot rescore its F1")
    check_a_referent(a_referent)
    pointed, truth = _objects(row["predicted"]), _objects(row["truth"])
    if a_referent == "member" and row["quantifier"] == "a":  # as scoring.reference_f1
        return 1.0 if len(pointed) == 1 and set(pointed) <= set(truth) else 0.0
    return set_f1(pointed, truth)


def rescore_final(results: pd.DataFrame, a_referent: str = "set") -> pd.DataFrame:
    """``results`` as the same runs under ``f1=final``: ``f1`` from the last pointing, ``mean_f1`` its running mean."""
    out = results.copy()
    out["f1"] = [final_f1(row, a_referent) for _, row in results.iterrows()]
    for _, index in out.groupby(["run", "agent"], sort=False).groups.items():
        part = out.loc[index].sort_values("task", kind="stable")
        out.loc[part.index, "mean_f1"] = running_mean(part["f1"].to_numpy(dtype=float))
    return out
