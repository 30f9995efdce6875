"""The tally of which instruction words the learners' wrong choices fail, on a hand-written trace."""

from __future__ import annotations

from itl.experiments.report.trace_confusions import COLUMNS, trace_confusions

TRACE = """=== run 0 · agent π_sem · a-referent=set
--- scene 0: o1 plain magenta rectangle; o2 starry red cube; o3 plain red cube; o4 dotted red cylinder
Teacher: Show me the two red cubes.
Learner: I think you are asking for this. (points to o2, o4)
Teacher: No. Here it is. (points to o2, o3)
Teacher: Show me a plain rectangle.
Learner: I think you are asking for this. (points to o1)
Teacher: Correct.
=== run 0 · agent π_base · a-referent=set
--- scene 0: o1 plain magenta rectangle; o2 starry red cube; o3 plain red cube; o4 dotted red cylinder
Teacher: Show me the two red cubes.
Learner: I think you are asking for this. (points to o1, o2, o3)
Teacher: No. Here it is. (points to o2, o3)
Teacher: Show me every plain object.
Learner: I think you are asking for this. (points to o1, o2)
Teacher: No. Here it is. (points to o1, o3)
"""


def test_wrong_objects_are_tallied_by_the_words_they_fail(tmp_path):
    path = tmp_path / "traces.txt"
    path.write_text(TRACE, encoding="utf-8")
    table = trace_confusions(path).set_index("agent")
    assert list(table.reset_index().columns) == COLUMNS
    # π_sem: o4 is red but a cylinder; π_base: o1 is neither red nor a cube, o2 is not plain
    assert table.loc["sem"].to_dict() == {"wrong objects": 1, "fails colour": 0, "fails shape": 1, "fails texture": 0,
                                          "fits every word": 0, "missed objects": 1}
    assert table.loc["base"].to_dict() == {"wrong objects": 2, "fails colour": 1, "fails shape": 1, "fails texture": 1,
                                           "fits every word": 0, "missed objects": 1}
    later = trace_confusions(path, from_task=1).set_index("agent")
    assert later.loc["sem", "wrong objects"] == 0 and later.loc["base", "wrong objects"] == 1
