"""Messages: rendering, parsing and the render -> parse round trip."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.language import (
    Answer,
    ClarificationQuestion,
    Correct,
    Description,
    ExplorationQuestion,
    Finished,
    Lexicon,
    Move,
    NoHereItIs,
    PointAnswer,
    Put,
    ShowMe,
    TaskCorrect,
    ThisIs,
    parse_message,
    render,
)
from itl.logic.formula import And, Atom, RefExpr, Var
from itl.logic.quantifiers import Quantifier as Q

X = Var("x")
FRUIT = Lexicon.default("fruit")


def ref(q, *preds):
    atoms = tuple(Atom(s, (X,)) for s in preds)
    return RefExpr(q, X, atoms[0] if len(atoms) == 1 else And(atoms))


RED_CUBE = ref(Q("the", 1), "red", "cube")
BLUE_CUBE = ref(Q("the", 1), "blue", "cube")

EXAMPLES = [
    (ShowMe(RED_CUBE), "Show me the one red cube."),
    (Move(ref(Q("every"), "dotted", "cylinder"), "left", BLUE_CUBE),
     "Move every dotted cylinder to the left of the one blue cube."),
    (Move(RED_CUBE, "right", BLUE_CUBE), "Move the one red cube to the right of the one blue cube."),
    (Move(RED_CUBE, "front", BLUE_CUBE), "Move the one red cube in front of the one blue cube."),
    (Move(RED_CUBE, "behind", BLUE_CUBE), "Move the one red cube behind the one blue cube."),
    (ExplorationQuestion(ref(Q("a"), "red", "cube")), "Before that, show me a red cube."),
    (ClarificationQuestion(ref(Q("a"), "cube"), pointing=("o3",)), "Before that, is this a cube? (points to o3)"),
    (NoHereItIs(pointing=("o3", "o5")), "No. Here it is. (points to o3, o5)"),
    (ThisIs(BLUE_CUBE, pointing=("o4",)), "No. This is the one blue cube. (points to o4)"),
    (Correct(), "Correct."),
    (Answer(True), "Yes."),
    (Answer(False), "No."),
    (Finished(), "I have finished the task."),
    (TaskCorrect(), "You have executed the task correctly."),
    (PointAnswer(pointing=("o2",)), "I think you are asking for this. (points to o2)"),
]


@pytest.mark.parametrize("message, text", EXAMPLES)
def test_render_and_parse(message, text):
    assert render(message) == text
    assert parse_message(text) == message


def test_put_with_the_basket():
    message = Put(ref(Q("the", 2), "granny_smith"))
    text = "Put the two granny smiths inside the basket."
    assert render(message, FRUIT) == text
    assert parse_message(text, lexicon=FRUIT) == message
    assert parse_message("Put the two granny smiths inside the one basket.", lexicon=FRUIT) == message


def test_pointing_argument_and_lenient_spelling():
    assert parse_message("no.  here it is", pointing=("o1",)) == NoHereItIs(pointing=("o1",))
    assert parse_message("before that, is this a cube", pointing=["o1"]) == \
        ClarificationQuestion(ref(Q("a"), "cube"), pointing=("o1",))
    assert parse_message("Show me the red cube") == ShowMe(RED_CUBE)


def test_move_splits_at_the_first_preposition():
    landmark = Description(Q("the", 1), ("cube",), "behind", Description(Q("a"), ("cone",))).to_refexpr()
    message = parse_message("Move the red cube to the left of the one cube behind a cone.")
    assert message == Move(RED_CUBE, "left", landmark)
    assert render(message) == "Move the one red cube to the left of the one cube behind a cone."


def test_move_target_with_pp_cannot_be_rendered():
    target = Description(Q("a"), ("cube",), "behind", Description(Q("a"), ("cone",))).to_refexpr()
    with pytest.raises(ValueError):
        render(Move(target, "left", RED_CUBE))


def test_speakers():
    assert ShowMe(RED_CUBE).speaker == "teacher"
    assert Finished().speaker == "learner"
    assert ClarificationQuestion(RED_CUBE, pointing=("o1",)).speaker == "learner"


def test_messages_that_need_pointing():
    with pytest.raises(ValueError):
        NoHereItIs()
    with pytest.raises(ValueError):
        ThisIs(RED_CUBE, pointing=("o 1",))


# ---- round trip over random messages -----------------------------------------------------------

quantifiers = st.one_of(
    st.sampled_from([Q("a"), Q("every"), Q("both")]),
    st.builds(Q, st.sampled_from(["the", "exactly", "at_most", "at_least", "all_but"]), st.integers(0, 12)),
)
refs = st.builds(lambda q, s: Description(q, (*sorted(s), "cube")).to_refexpr(),
                 quantifiers, st.sets(st.sampled_from(["red", "dotted", "blue", "dax"]), max_size=2))
pointings = st.lists(st.sampled_from([f"o{i}" for i in range(1, 9)]), min_size=1, max_size=3, unique=True).map(tuple)
optional_pointing = st.one_of(st.just(()), pointings)
messages = st.one_of(
    st.builds(lambda r, p: ShowMe(r, pointing=p), refs, optional_pointing),
    st.builds(lambda a, rel, b: Move(a, rel, b), refs, st.sampled_from(["left", "right", "front", "behind"]), refs),
    st.builds(lambda r, c: Put(r, c), refs, refs),
    st.builds(ExplorationQuestion, refs),
    st.builds(lambda r, p: ClarificationQuestion(r, pointing=p), refs, pointings),
    st.builds(lambda p: NoHereItIs(pointing=p), pointings),
    st.builds(lambda r, p: ThisIs(r, pointing=p), refs, pointings),
    st.builds(lambda b, p: Answer(b, pointing=p), st.booleans(), optional_pointing),
    st.sampled_from([Correct(), Finished(), TaskCorrect()]),
    st.builds(lambda p: PointAnswer(pointing=p), pointings),
)


@settings(max_examples=300, deadline=None)
@given(messages)
def test_round_trip(message):
    text = render(message)
    assert parse_message(text) == message
    assert render(parse_message(text)) == text
