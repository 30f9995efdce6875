"""What the protocols' configs share: each shared field's label, default, allowed values and check, once.

A protocol's config is a frozen dataclass deriving from :class:`ProtocolConfig`; it declares its fields in
its own order (the order of its ``config.json``) and takes a shared field from its :class:`Setting`, e.g.
``runs: int = RUNS.field()`` or ``agents: tuple[str, ...] = AGENTS.field(("sem", "base"))``.
:meth:`ProtocolConfig.__post_init__` runs every declared field's check and then :meth:`ProtocolConfig.problems`,
which a protocol extends with the checks that involve several fields, and raises one :class:`ItlError`
naming everything that is wrong.  The command line takes the same labels, defaults and allowed values.

Allowed values that live in modules importing torch (the agents, the readings of the dialogue policy) are
:class:`Choices`, loaded on first use, so that building the command line imports none of them.  This module
also holds the result-row helpers every protocol uses (:func:`ids`, :func:`reading_text`, :func:`finish_rows`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import MISSING, dataclass
from typing import Any, ClassVar, TypeVar

from itl.analysis.readings import A_REFERENTS, QUESTION_POLICIES, QUESTION_POLICY_ALIASES, TASK_THEORIES
from itl.errors import ItlError
from itl.experiments.protocols.config_codec import ConfigCodec

T = TypeVar("T", bound="ProtocolConfig")
Check = Callable[["Setting", Any, Any, Mapping[str, Any]], list[str]]


class Choices(Sequence[str]):
    """The allowed values of a setting, loaded by ``load`` on first use (an argparse ``choices`` too)."""

    def __init__(self, load: Callable[[], Sequence[str]]):
        self._load = load
        self._values: tuple[str, ...] | None = None

    @property
    def values(self) -> tuple[str, ...]:
        if self._values is None:
            self._values = tuple(self._load())
        return self._values

    def __getitem__(self, i):  # type: ignore[override]
        return self.values[i]

    def __len__(self) -> int:
        return len(self.values)

    def __iter__(self) -> Iterator[str]:
        return iter(self.values)

    def __contains__(self, value: object) -> bool:
        return value in self.values

    def __repr__(self) -> str:
        return f"Choices({', '.join(self.values)})"


def _presets() -> Sequence[str]:
    from itl.interaction.agent import PRESETS

    return tuple(PRESETS)


def _fallback_rules() -> Sequence[str]:
    from itl.grounding.fallback import FALLBACK_RULES

    return FALLBACK_RULES


def _question_sets() -> Sequence[str]:
    from itl.dialogue.questions import QUESTION_SETS

    return QUESTION_SETS


def _entropies() -> Sequence[str]:
    from itl.dialogue.quantities import ENTROPIES

    return ENTROPIES


def _act_values() -> Sequence[str]:
    from itl.dialogue.quantities import ACT_VALUES

    return ACT_VALUES


def _trainers() -> Sequence[str]:
    from itl.dialogue.sarsa import TRAINERS

    return TRAINERS
def _entropy_scopes() -> Sequence[str]:
    from itl.dialogue.quantities import ENTROPY_SCOPES

    return ENTROPY_SCOPES


def _new_symbol_labels() -> Sequence[str]:
    from itl.belief.config import NEW_SYMBOL_LABELS

    return NEW_SYMBOL_LABELS


def _quantifier_mixes() -> Sequence[str]:
    from itl.interaction.tasks import QUANTIFIER_MIXES

    return QUANTIFIER_MIXES


def _f1_readings() -> Sequence[str]:
    from itl.interaction.scoring import F1_READINGS

    return F1_READINGS
def _act_eigs() -> Sequence[str]:
    from itl.dialogue.quantities import ACT_EIGS

    return ACT_EIGS


def _symbols() -> Sequence[str]:
    from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

    return COLOURS + SHAPES + TEXTURES


PRESET_NAMES = Choices(_presets)
FALLBACK_RULES = Choices(_fallback_rules)
QUESTION_SETS = Choices(_question_sets)
ENTROPIES = Choices(_entropies)
ACT_VALUES = Choices(_act_values)
TRAINER_NAMES = Choices(_trainers)
F1_READINGS = Choices(_f1_readings)
ACT_EIGS = Choices(_act_eigs)
BASKETS = ("grounded", "fixed")  # the basket of a put task: grounded by its detector scores, or known and fixed
ENTROPY_SCOPES = Choices(_entropy_scopes)
NEW_SYMBOL_LABELS = Choices(_new_symbol_labels)
QUANTIFIER_MIXES = Choices(_quantifier_mixes)
SCENE_SOURCES = ("sim", "synthetic")  # itl.interaction.scenes.world_factory
PRIOR_SETTINGS: dict[str, float] = {"default": 0.5, "optimistic": 0.7, "pessimistic": 0.3}  # texture base weights


def english_list(items: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


# ---- checks: (setting, value, config, field params) -> problems --------------------------------------

def one_of(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    choices = params.get("choices", s.choices)
    if value in choices:
        return []
    hint = params.get("hints", {}).get(value, "")
    return [f"{s.label} {value!r} is not one of {', '.join(choices)}{hint}"]


def probability(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and 0.0 <= value <= 1.0
    return [] if ok else [f"{s.label} {value!r} is not in [0, 1]"]


def non_negative_number(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value) and value >= 0
    return [] if ok else [f"{s.label} {value!r} must be a non-negative number"]


def non_negative_integer(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    ok = isinstance(value, int) and not isinstance(value, bool) and value >= 0
    return [] if ok else [f"{s.label} must be a non-negative integer{s.note}, got {value!r}"]


def object_range(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    lo, hi = value
    least = params.get("least", 1)
    if least <= lo <= hi:
        return []
    return [f"objects range {lo}-{hi} is empty or {'not positive' if least == 1 else f'below {least}'}"]


def agent_names(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    allowed = params.get("choices", PRESET_NAMES)
    problems = []
    unknown = [a for a in value if a not in allowed]
    if unknown or not value:
        problems.append(f"unknown agents {unknown}; expected some of {', '.join(allowed)}")
    twice = sorted({a for a in value if value.count(a) > 1})
    if twice:
        problems.append(f"agents {', '.join(twice)} named more than once")
    return problems


def symbol_priors(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    symbols = _symbols()
    unused = sorted(set(value) - set(symbols))
    if not unused:  # a misspelt symbol would otherwise leave its prior at the default, silently
        return []
    return [f"priors for {', '.join(unused)}: no task of this protocol uses {'it' if len(unused) == 1 else 'them'} "
            f"(its symbols: {', '.join(symbols)})"]


def theta_file(s: Setting, value: Any, config: Any, params: Mapping[str, Any]) -> list[str]:
    from itl.dialogue.policy import theta_problems

    return theta_problems(value, config.theta_agents() if config.theta == "file" else [])


@dataclass(frozen=True)
class Setting:
    """One config field as the protocols share it: its label in messages and on the command line (as
    ``--label`` with dashes), its default, its allowed values and its check.  ``count``: a positive
    integer (the failing ones are named together); ``aliases``: old spellings, read as the new one."""

    label: str
    check: Check | None = None
    default: Any = None
    factory: Callable[[], Any] | None = None
    choices: Sequence[str] = ()
    count: bool = False
    note: str = ""
    aliases: Mapping[str, str] = dataclasses.field(default_factory=dict)

    def field(self, default: Any = MISSING, **params: Any) -> Any:
        """The dataclass field of this setting (``default`` and ``params`` override the shared ones)."""
        meta = {"setting": self, "params": params}
        if default is not MISSING:
            return dataclasses.field(default=default, metadata=meta)
        if self.factory is not None:
            return dataclasses.field(default_factory=self.factory, metadata=meta)
        return dataclasses.field(default=self.default, metadata=meta)  # None unless the setting gives one


RUNS = Setting("runs", default=5, count=True)
TASKS = Setting("tasks", default=60, count=True)
TASKS_PER_SCENE = Setting("tasks per scene", default=2, count=True)
TRAIN_TASKS = Setting("training tasks", default=300, count=True)
MAX_ATTEMPTS = Setting("attempts", default=5, count=True)
OBJECTS = Setting("objects", object_range, default=(6, 8))
QUANTIFIER_PROB = Setting("quantifier probability", probability, default=0.7)
RELATIONAL = Setting("relational probability", probability, default=0.0)
AGENTS = Setting("agents", agent_names, choices=PRESET_NAMES)
FEATURIZER = Setting("featurizer", default="default")
FEATURIZER_DIR = Setting("featurizer dir", default=None)
SCENES = Setting("scenes", default="sim", choices=SCENE_SOURCES)
TAU = Setting("tau")  # default itl.belief.DEFAULT_TAU, given by each protocol (this module imports no torch)
SEED = Setting("seed", non_negative_integer, default=0)
SYMBOL_PRIORS = Setting("priors", symbol_priors, factory=dict)
PRIOR_SETTING = Setting("priors", one_of, default="default", choices=tuple(PRIOR_SETTINGS))
A_REFERENT = Setting("a-referent", one_of, default="set", choices=A_REFERENTS)
TASK_THEORY = Setting("task-theory", one_of, default="stored", choices=TASK_THEORIES)
SUPPORT_FALLBACK = Setting("support fallback", one_of, default="random", choices=FALLBACK_RULES)
FEATURE_NOISE = Setting("feature noise", non_negative_number, default=0.0)
THETA = Setting("theta", one_of)  # sources and default per protocol
THETA_VALUES = Setting("theta values", theta_file, factory=dict)
QUESTION_SET = Setting("questions", one_of, default="code", choices=QUESTION_SETS)
QUESTION_POLICY = Setting("questions", one_of, default="eig", choices=QUESTION_POLICIES,
                          aliases=QUESTION_POLICY_ALIASES)
ENTROPY = Setting("entropy", one_of, default="marginals", choices=ENTROPIES)
ACT_VALUE = Setting("act-value", one_of, default="referent", choices=ACT_VALUES)
ACT_EIG = Setting("act-eig", one_of, default="mean", choices=ACT_EIGS)
BASKET = Setting("basket", one_of, default="fixed", choices=BASKETS)
EIG_SAMPLES = Setting("eig-samples", non_negative_integer, default=0, note=" (0: exact)")
C_POINT = Setting("c-point", non_negative_number, default=0.1)  # = itl.interaction.scoring.DEFAULT_COSTS
C_REF = Setting("c-ref", non_negative_number, default=0.1)
TRAINER = Setting("trainer", one_of, default="code", choices=TRAINER_NAMES)  # = itl.dialogue.sarsa.DEFAULT_TRAINER
F1 = Setting("f1", one_of, default="first", choices=F1_READINGS)  # which decision's prediction F1 scores
ENTROPY_SCOPE = Setting("entropy-scope", one_of, default="task", choices=ENTROPY_SCOPES)  # the atoms H[b] sums over
NEW_SYMBOL_LABEL = Setting("new-symbol-label", one_of, default="prior", choices=NEW_SYMBOL_LABELS)
MOVE_QUANTIFIERS = Setting("move-quantifiers", one_of, default="code", choices=QUANTIFIER_MIXES)

# readings recorded only away from the value every earlier result was made with (field -> that value)
OPTIONAL_READINGS: dict[str, str] = {"f1": "final", "entropy_scope": "all", "new_symbol_label": "prior",
                                     "move_quantifiers": "protocol", "act_eig": "pairs", "basket": "grounded"}
EIG_READINGS = ("entropy_scope", "act_eig")  # read only by the EIG question policy: recorded only with it


def setting_of(config_class: type, name: str) -> tuple[Setting, Mapping[str, Any]]:
    """The :class:`Setting` of field ``name`` of a config class and the field's own params."""
    for f in dataclasses.fields(config_class):
        if f.name == name:
            return f.metadata["setting"], f.metadata["params"]
    raise KeyError(name)


@dataclass(frozen=True)
class ProtocolConfig(ConfigCodec):
    """The base of every protocol's config: checks its fields' settings, then :meth:`problems`.

    ``reading_fields`` names the protocol's readings (docs/method.md, Readings); ``previous_reading`` what a
    results folder written before a reading existed used (its config.json lacks the field)."""

    reading_fields: ClassVar[tuple[str, ...]] = ()
    previous_reading: ClassVar[Mapping[str, Any]] = {}

    def __post_init__(self) -> None:
        declared = [(f.name, f.metadata["setting"], f.metadata["params"])
                    for f in dataclasses.fields(self) if "setting" in f.metadata]
        for name, s, _ in declared:  # an old spelling is stored as the new one
            value = getattr(self, name)
            if isinstance(value, str) and value in s.aliases:
                object.__setattr__(self, name, s.aliases[value])
        problems: list[str] = []
        not_positive = [s.label for name, s, _ in declared if s.count and not _positive(getattr(self, name))]
        if not_positive:
            problems.append(f"{english_list(not_positive)} must be positive")
        for name, s, params in declared:
            if s.check is not None:
                problems += s.check(s, getattr(self, name), self, params)
        problems += self.problems()
        if problems:
            raise ItlError("; ".join(problems))

    def problems(self) -> list[str]:
        """What is wrong beyond the single fields (a protocol's cross-field checks)."""
        return []

    def theta_agents(self) -> list[str]:
        """The agents a θ file must give θ for."""
        return list(getattr(self, "agents", ()))

    def reading_names(self) -> tuple[str, ...]:
        return self.reading_fields + self.optional_readings()

    def optional_readings(self) -> tuple[str, ...]:
        """Readings recorded only away from the value every earlier result was made with (:data:`OPTIONAL_READINGS`):
        e.g. ``f1`` unless ``final``, ``entropy_scope`` unless ``all`` (so results under those values read exactly
        as before the reading existed)."""
        return tuple(k for k, d in OPTIONAL_READINGS.items() if getattr(self, k, d) != d)

    def reading(self) -> dict[str, str]:
        """The protocol's readings (docs/method.md, Readings) as field → value, e.g. {"a_referent": "set", ...}."""
        return {k: str(getattr(self, k)) for k in self.reading_names()}

    @classmethod
    def from_dict(cls: type[T], d: dict) -> T:
        d = dict(d)
        fields = {f.name for f in dataclasses.fields(cls)}
        for k, v in cls.previous_reading.items():  # folders written before the option: what the code did then
            if k in fields:
                d.setdefault(k, v)
        return super().from_dict(d)  # type: ignore[misc]


def _positive(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 1


# ---- result rows -------------------------------------------------------------------------------------

def ids(objects: Sequence[str], items: object) -> str:
    """Object ids of ``items``, space-joined in the scene's order."""
    return " ".join(sorted(items, key=objects.index))  # type: ignore[call-overload,attr-defined]


def reading_text(config: Any) -> str:
    """``a-referent=set, task-theory=stored``: the reading a results folder was made with (as CLI options)."""
    return ", ".join(f"{k.replace('_', '-')}={v}" for k, v in config.reading().items())


def finish_rows(rows: list[dict], digits: int | None = None) -> list[dict]:
    """Add each row's ``cum_reward`` (rounded to ``digits`` decimals if given) and ``mean_f1`` (the running
    mean of F1), over the rows in order."""
    from itl.interaction.scoring import cumulative_reward, running_mean

    for r, c, m in zip(rows, cumulative_reward([r["reward"] for r in rows]), running_mean([r["f1"] for r in rows]),
                       strict=True):
        r["cum_reward"], r["mean_f1"] = (float(c) if digits is None else round(float(c), digits)), float(m)
    return rows
