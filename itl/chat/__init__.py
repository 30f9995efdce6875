"""A person teaches the learner: ``itl chat`` in the terminal and :class:`Session` in notebooks.

- :mod:`~itl.chat.teacher` — :class:`HumanTeacher`, the Teacher protocol for a person (or a script);
- :mod:`~itl.chat.reading` — the person's line → a message (pointing by ids, the English parser);
- :mod:`~itl.chat.session` — :class:`Session`: tasks, answers, feedback, ``:commands``, memory;
- :mod:`~itl.chat.policy` — the dialogue policy in the chat (EIG, docs/method.md, Dialogue; or never ask);
- :mod:`~itl.chat.feedback` — what feedback on an answer adds to Δ;
- :mod:`~itl.chat.scenes`, :mod:`~itl.chat.pictures` — the scenes and the pictures of pointing;
- :mod:`~itl.chat.typos` — "did you mean 'yellow'?" before a one-edit typo becomes a new word;
- :mod:`~itl.chat.script` — a script line that answers a move the learner did not make stops the script;
- :mod:`~itl.chat.terminal` — the read–eval loop (line editing, history, scripts, Ctrl-C / Ctrl-D).
"""

from itl.chat.policy import ActDirectly, EIGQuestions, QuestionPolicy, default_policy
from itl.chat.session import Reply, Session, SessionClosed
from itl.chat.teacher import HumanTask, HumanTeacher

__all__ = ["ActDirectly", "EIGQuestions", "HumanTask", "HumanTeacher", "QuestionPolicy", "Reply", "Session", "SessionClosed",
           "default_policy"]
