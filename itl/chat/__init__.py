"""A person teaches the learner: ``itl chat`` in the terminal and :class:`Session` in notebooks.

- :mod:`~itl.chat.teacher` — :class:`HumanTeacher`, the Teacher protocol for a person (or a script);
- :mod:`~itl.chat.reading` — the person's line → a message (pointing by ids, the English parser);
- :mod:`~itl.chat.session` — :class:`Session`: reads the person's lines (tasks, replies, commands);
- :mod:`~itl.chat.commands` — the ``:commands`` (``:belief``, ``:why``, ``:scene``, ``:save``, …);
- :mod:`~itl.chat.program_view` — ``:program`` (short) and ``:program all``;
- :mod:`~itl.chat.undo` — ``:undo``: the person's last line taken back, with all it caused;
- :mod:`~itl.chat.role` — what the commands and views need of a session (a Protocol: no import circle);
- :mod:`~itl.chat.memory` — the memory file: loaded into the first scene, saved on ``:save`` / ``:quit`` / close;
- :mod:`~itl.chat.stage` — the scenes on the table and their pictures, shown inline in a notebook;
- :mod:`~itl.chat.summary` — how a session shows itself (``repr``, the notebook's HTML view);
- :mod:`~itl.chat.reply` — :class:`Reply`, what the session answers to a line;
- :mod:`~itl.chat.conversation` — the turns: the experiments' one rollout, one reply at a time;
- :mod:`~itl.chat.replies` — what the person's replies mean and the pointing they need;
- :mod:`~itl.chat.policy` — the learner's question policy in the chat (eig, never, fixed);
- :mod:`~itl.chat.scenes`, :mod:`~itl.chat.pictures` — the scenes and the pictures of pointing;
- :mod:`~itl.chat.typos` — "did you mean 'yellow'?" before a one-edit typo becomes a new word;
- :mod:`~itl.chat.script` — a script line that answers a move the learner did not make stops the script;
- :mod:`~itl.chat.terminal` — the read–eval loop (line editing, history, scripts, Ctrl-C / Ctrl-D).
"""

from itl.chat.reply import Reply, SessionClosed
from itl.chat.session import Session
from itl.chat.teacher import HumanTask, HumanTeacher

__all__ = ["HumanTask", "HumanTeacher", "Reply", "Session", "SessionClosed"]
