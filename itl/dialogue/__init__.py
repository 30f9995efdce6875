"""The decision mathematics of dialogue under unawareness (docs/method.md, Dialogue; thesis ch. 5).

Before acting the learner may ask questions; a linear Q over the expected information gain and the expected
reward of each candidate action picks what to say.  This package only computes (it imports nothing from the
conversation layer); the agent's question policy (:mod:`itl.interaction.question_policy`) uses it:

- :mod:`~itl.dialogue.actions` — what the learner can do: :class:`Act` or a question;
- :mod:`~itl.dialogue.questions` — the candidate questions of a task (docs/method.md, Protocols), never one already asked;
- :mod:`~itl.dialogue.costs` — the expected cost C̃(q) used in decisions (C(q) is in interaction.scoring);
- :mod:`~itl.dialogue.referents` — the candidate referents of an expression with non-zero probability,
  enumerated object by object on the circuit (never all 2^|O| subsets);
- :mod:`~itl.dialogue.answers` — the possible answers of an action, analysed as the agent decides;
- :mod:`~itl.dialogue.quantities` — H[b] and the act's expected reward E[R];
- :mod:`~itl.dialogue.eig` — the expected information gain I[b, a] (exact or Monte Carlo);
- :mod:`~itl.dialogue.policy` — Q(b, a) = θ·h(b, a) and the greedy / ε-greedy choice;
- :mod:`~itl.dialogue.move_values` — E[R] and the outcomes of a rearrangement's act (two referents at once);
- :mod:`~itl.dialogue.sarsa` — episodic semi-gradient SARSA (Algorithm 2).
"""

from itl.dialogue.actions import Act, Action, is_question
from itl.dialogue.answers import PossibleAnswer
from itl.dialogue.policy import THESIS_THETA, CandidateScore, Decision, DecisionSettings, Policy
from itl.dialogue.questions import candidate_questions

__all__ = [
    "THESIS_THETA",
    "Act",
    "Action",
    "CandidateScore",
    "Decision",
    "DecisionSettings",
    "Policy",
    "PossibleAnswer",
    "candidate_questions",
    "is_question",
]
