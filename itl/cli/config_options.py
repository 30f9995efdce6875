"""Options taken from the protocols' config settings, and the old option spellings kept for one release.

``add_setting`` gives an option the allowed values of its config setting (loaded only when an option is
parsed or help is shown, so building the command line imports no torch); its default is ``None``: the
config's own default applies unless the option is given (:func:`given`).  ``add_deprecated`` keeps an old
option name working, hidden from help, with a one-line note on stderr.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import Any


def add_setting(parser: Any, *names: str, choices: Sequence[str] | None = None, **kwargs: Any) -> argparse.Action:
    """``parser.add_argument(*names, **kwargs)`` with ``choices`` attached after the action is made (argparse
    would otherwise list lazily loaded choices while adding the option)."""
    kwargs.setdefault("default", None)
    action = parser.add_argument(*names, **kwargs)
    action.choices = choices
    return action


def given(**values: Any) -> dict[str, Any]:
    """The config fields whose options were given (``None``: the config's default)."""
    return {k: v for k, v in values.items() if v is not None}


class _Deprecated(argparse.Action):
    def __init__(self, option_strings: list[str], dest: str, new: str = "", convert: Callable[[str], Any] | None = None,
                 **kwargs: Any):
        super().__init__(option_strings, dest, **kwargs)
        self.new, self.convert = new, convert

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: Any,
                 option_string: str | None = None) -> None:
        print(f"{parser.prog}: {option_string} is deprecated, use {self.new}", file=sys.stderr)
        setattr(namespace, self.dest, self.convert(values) if self.convert else values)


def add_deprecated(parser: Any, old: str, new: argparse.Action, convert: Callable[[str], Any] | None = None) -> None:
    """Keep ``old`` as a hidden alias of the option ``new`` (same destination and allowed values)."""
    action = parser.add_argument(old, dest=new.dest, action=_Deprecated, new=new.option_strings[0], convert=convert,
                                 type=new.type, metavar=new.metavar, default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    action.choices = new.choices


def question_policy(old_spellings: dict[str, str]) -> Callable[[str], str]:
    """The ``--question-policy`` value type: an old spelling (``none``) is read as the new one, with a note."""
    def convert(text: str) -> str:
        if text in old_spellings:
            print(f"itl: question policy {text!r} is now spelt {old_spellings[text]!r}", file=sys.stderr)
            return old_spellings[text]
        return text

    return convert
