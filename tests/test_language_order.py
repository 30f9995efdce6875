"""One modifier order (texture, colour, shape) for every label list the library writes."""

from __future__ import annotations

import itertools

from itl_sims.concepts import COLOURS, SHAPES, TEXTURES

from itl.language import describe, order_labels


def test_texture_colour_shape_for_every_block() -> None:
    for t, c, s in itertools.product(TEXTURES, COLOURS, SHAPES):
        assert order_labels({s, c, t}) == (t, c, s)


def test_within_a_group_the_concept_list_order_and_object_dropped() -> None:
    assert order_labels({"object", "cube"}) == ("cube",)
    assert order_labels(set(COLOURS)) == COLOURS
    assert order_labels({"zzz", "red", "dotted"}) == ("dotted", "zzz", "red")  # unknown: after textures
    assert describe("_the_1_q", {"red"}).symbols == ("red", "object")
