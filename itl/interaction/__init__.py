"""The interaction: worlds, the teacher, task streams, the conversation environment, agents, scoring.

- :mod:`~itl.interaction.world` — a scene as ground truth + embeddings (+ the simulator), with moves;
- :mod:`~itl.interaction.scenes` — world factories (MuJoCo or synthetic);
- :mod:`~itl.interaction.tasks` — tasks and task streams;
- :mod:`~itl.interaction.move_tasks` — rearrangement tasks ("Move r1 <rel> r2.", "Put r inside the basket.");
- :mod:`~itl.interaction.teacher` — the ``Teacher`` protocol and the simulated teacher; :mod:`~itl.interaction.ground_truth` — what it knows;
- :mod:`~itl.interaction.actions` — the learner's pick / place actions;
- :mod:`~itl.interaction.turns` — the turn rules of each task kind (valid replies, the end, corrections);
- :mod:`~itl.interaction.env` — ``ConversationEnv`` (Gymnasium style) and its attempt / turn limits;
- :mod:`~itl.interaction.rollout` — the one loop every protocol and the chat play a task through;
- :mod:`~itl.interaction.agent` — agents as switch sets (π_sem, π_base, π_mix1, π_mix2, π_corr), and
  ``Agent.analyse``, the one place that decides what a reply adds to Δ;
- :mod:`~itl.interaction.question_policy` — the one question policy (eig | never | fixed);
- :mod:`~itl.interaction.move_session` — the learner's side of a rearrangement task (its states, the act
  value); :mod:`~itl.interaction.planner` — pick / place from M̂;
- :mod:`~itl.interaction.scoring` — rewards, F1, learning curves.
"""

from itl.dialogue.costs import Costs
from itl.interaction.actions import Pick, Place
from itl.interaction.agent import PRESETS, Agent, AgentSpec, agent_spec
from itl.interaction.env import AttemptLimit, ConversationEnv, Percept, TurnLimit, make_env
from itl.interaction.ground_truth import GroundTruth
from itl.interaction.scoring import reward
from itl.interaction.tasks import RearrangementTask, ReferenceTask, Stream, Task
from itl.interaction.teacher import SimulatedTeacher, Teacher
from itl.interaction.world import World

__all__ = [
    "PRESETS",
    "Agent",
    "AgentSpec",
    "AttemptLimit",
    "ConversationEnv",
    "TurnLimit",
    "make_env",
    "Costs",
    "GroundTruth",
    "Percept",
    "Pick",
    "Place",
    "RearrangementTask",
    "ReferenceTask",
    "SimulatedTeacher",
    "Stream",
    "Task",
    "Teacher",
    "World",
    "agent_spec",
    "reward",
]
