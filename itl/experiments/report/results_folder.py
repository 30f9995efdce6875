"""Where ``itl reproduce all`` leaves each experiment's per-run CSVs, read back for the scoreboard.

The layout is the one the chapter commands write (docs/results/README.md): ``chapter4/readings/<reading>/``,
``chapter4/sweeps/<reading>/<sweep>/<setting>/``, ``relational/``, ``chapter5/<reading>/theta_<θ>/``,
``chapter6/rearrangement/<reading>/priors_<prior>/`` and ``chapter6/fruit/<reading>/``.  A folder without its
``results.csv`` reads as None (not run).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from itl.errors import ItlError

CHAPTERS = ("chapter4", "relational", "chapter5", "chapter6")
INITIAL = {"tasks_per_scene": "2", "objects": "6-8", "quantifier_prob": "0.7"}  # chapter 4's initial setup


class ResultsFolder:
    """The result CSVs under ``root`` (a folder ``itl reproduce all --out`` wrote)."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        if not self.root.is_dir():
            raise ItlError(f"no results folder at {self.root}")
        if not any((self.root / c).is_dir() for c in CHAPTERS):
            raise ItlError(f"{self.root} is not a folder `itl reproduce all` wrote (it has none of "
                           f"{', '.join(c + '/' for c in CHAPTERS)})")
        self._frames: dict[str, pd.DataFrame | None] = {}

    def csv(self, relative: str) -> pd.DataFrame | None:
        """The CSV at ``relative`` (read once), None if absent."""
        if relative not in self._frames:
            path = self.root / relative
            self._frames[relative] = pd.read_csv(path, keep_default_na=False) if path.is_file() else None
        return self._frames[relative]

    def text(self, relative: str) -> str | None:
        path = self.root / relative
        return path.read_text(encoding="utf-8") if path.is_file() else None

    def readings(self, under: str, inner: str = "results.csv") -> list[str]:
        """The reading folders under ``under`` that hold ``inner`` (sorted; ``inner`` "": every folder)."""
        base = self.root / under
        if not base.is_dir():
            return []
        return sorted(p.name for p in base.iterdir() if p.is_dir() and (not inner or (p / inner).is_file()))

    # ---- one experiment's results ---------------------------------------------------------------

    def chapter4(self, reading: str, setting: str = "main") -> pd.DataFrame | None:
        """Chapter 4 under ``reading`` at ``setting`` ("main" or ``objects=4-6`` ...; the initial setup's
        values are the main folder)."""
        if setting == "main":
            return self.csv(f"chapter4/readings/{reading}/results.csv")
        name, value = setting.split("=")
        if INITIAL.get(name) == value:
            return self.csv(f"chapter4/readings/{reading}/results.csv")
        return self.csv(f"chapter4/sweeps/{reading}/{name.replace('_', '-')}/{name}_{value}/results.csv")

    def relational(self) -> pd.DataFrame | None:
        return self.csv("relational/results.csv")

    def chapter5(self, reading: str, name: str = "results.csv") -> pd.DataFrame | None:
        """``reading`` is ``<reading>/theta_<θ>``."""
        return self.csv(f"chapter5/{reading}/{name}")

    def chapter5_readings(self) -> list[str]:
        return [f"{r}/{t}" for r in self.readings("chapter5", "") for t in self.readings(f"chapter5/{r}")]

    def rearrangement(self, reading: str, priors: str) -> pd.DataFrame | None:
        return self.csv(f"chapter6/rearrangement/{reading}/priors_{priors}/results.csv")

    def rearrangement_readings(self) -> list[str]:
        return self.readings("chapter6/rearrangement", "priors_default/results.csv")

    def fruit(self, reading: str, name: str = "results.csv") -> pd.DataFrame | None:
        return self.csv(f"chapter6/fruit/{reading}/{name}")
