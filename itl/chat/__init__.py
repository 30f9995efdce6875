"""A person teaches the learner: ``itl chat`` in the terminal and :class:`Session` in notebooks.

- :mod:`~itl.chat.teacher` — :class:`HumanTeacher`, the Teacher protocol for a person (or a script);
- :mod:`~itl.chat.reading` — the person's line → a message (pointing by ids, the English parser);
- :mod:`~itl.chat.session` — :class:`Session`: the turns of tasks, answers and feedback;
- :mod:`~itl.chat.commands` — the ``:commands`` (``:belief``, ``:why``, ``:scene``, ``:save``, …);
- :mod:`~itl.chat.memory` — the memory file: loaded into the first scene, saved on ``:save`` / ``:quit`` / close;
- :mod:`~itl.chat.stage` — the scenes on the table and their pictures, shown inline in a notebook;
- :mod:`~itl.chat.summary` — how a session shows itself (``repr``, the notebook's HTML view);
- :mod:`~itl.chat.reply` — :class:`Reply`, what the session answers to a line;
- :mod:`~itl.chat.policy` — the dialogue policy in the chat (EIG, docs/method.md, Dialogue; or never ask);
- :mod:`~itl.chat.feedback` — what feedback on an answer adds to Δ;
- :mod:`~itl.chat.scenes`, :mod:`~itl.chat.pictures` — the scenes and the pictures of pointing;
- :mod:`~itl.chat.typos` — "did you mean 'yellow'?" before a one-edit typo becomes a new word;
- :mod:`~itl.chat.script` — a script line that answers a move the learner did not make stops the script;
- :mod:`~itl.chat.terminal` — the read–eval loop (line editing, history, scripts, Ctrl-C / Ctrl-D).
"""

from itl.chat.policy import ActDirectly, EIGQuestions, QuestionPolicy, default_policy
from itl.chat.reply import Reply, SessionClosed
from itl.chat.session import Session
from itl.chat.teacher import HumanTask, HumanTeacher

__all__ = ["ActDirectly", "EIGQuestions", "HumanTask", "HumanTeacher", "QuestionPolicy", "Reply", "Session", "SessionClosed",
           "default_policy"]
