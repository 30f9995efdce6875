"""The config settings behind the protocol configs and the command line: old spellings still read."""

from __future__ import annotations

import pytest

from itl.cli import build_parser
from itl.errors import ItlError


def test_old_question_policy_spelling_is_read_as_never() -> None:
    from itl.experiments.protocols.rearrangement import RearrangementConfig

    old = RearrangementConfig(questions="none")
    assert old.questions == "never" and old.reading()["questions"] == "never"
    assert RearrangementConfig.from_dict({**RearrangementConfig().to_dict(), "questions": "none"}) == \
        RearrangementConfig(questions="never")
    with pytest.raises(ItlError, match="questions 'sometimes' is not one of eig, never, fixed"):
        RearrangementConfig(questions="sometimes")


@pytest.mark.parametrize("argv, dest, value, note", [
    (["chat", "--questions", "never"], "questions", "never", "--questions is deprecated, use --question-policy"),
    (["chat", "--question-policy", "never"], "questions", "never", ""),
    (["experiment", "dialogue", "--out", "x", "--questions", "subsets"], "question_set", "subsets",
     "--questions is deprecated, use --question-set"),
    (["experiment", "fruit", "--out", "x", "--question-policy", "none"], "question_policy", "never",
     "question policy 'none' is now spelt 'never'"),
    (["episode", "--out", "x", "--question-policy", "fixed"], "question_policy", "fixed", ""),
])
def test_option_spellings(capsys, argv, dest, value, note) -> None:
    args = build_parser().parse_args(argv)
    err = capsys.readouterr().err
    assert getattr(args, dest) == value
    assert (note in err and len(err.strip().splitlines()) == 1) if note else err == ""


def test_unset_options_leave_the_config_defaults() -> None:
    from itl.cli.dialogue_options import dialogue_fields

    args = build_parser().parse_args(["experiment", "dialogue", "--out", "x", "--c-ref", "0.3"])
    assert dialogue_fields(args) == {"c_ref": 0.3}  # exact: an option parsed


def test_shared_checks_name_the_failing_field() -> None:
    from itl.experiments.protocols.dialogue import DialogueConfig
    from itl.experiments.protocols.resolution import ResolutionConfig

    with pytest.raises(ItlError, match=r"^tasks and tasks per scene must be positive$"):
        ResolutionConfig(tasks=0, tasks_per_scene=0)
    with pytest.raises(ItlError, match=r"unknown agents \['corr'\]"):
        DialogueConfig(agents=("corr",))
