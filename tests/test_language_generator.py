"""Generator: examples and the generator -> parser round trip."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from itl.language import Description, GenerationError, Lexicon, describe, generate, generate_labels, parse_refexpr
from itl.language.generator import determiner, is_plural
from itl.logic.formula import And, Atom, Not, Or, Quantified, RefExpr, Var
from itl.logic.model import SPATIAL_RELATIONS
from itl.logic.quantifiers import Quantifier as Q

X, X1 = Var("x"), Var("x1")
FRUIT = Lexicon.default("fruit")


@pytest.mark.parametrize("quantifier, labels, text", [
    (Q("the", 1), {"red", "cube"}, "the one red cube"),
    (Q("the", 2), {"cube", "red", "dotted"}, "the two dotted red cubes"),
    (Q("the", 1), {"red"}, "the one red object"),
    (Q("a"), set(), "an object"),
    (Q("a"), {"object"}, "an object"),
    (Q("a"), {"red", "cube"}, "a red cube"),
    (Q("a"), {"starry", "cylinder"}, "a starry cylinder"),
    (Q("every"), {"cube", "plain", "green"}, "every plain green cube"),
    (Q("both"), {"rectangle"}, "both rectangles"),
    (Q("exactly", 1), {"cube"}, "exactly one cube"),
    (Q("exactly", 0), {"cube"}, "exactly 0 cubes"),
    (Q("at_most", 3), {"cyan", "cylinder"}, "at most three cyan cylinders"),
    (Q("at_least", 12), {"grey", "object"}, "at least 12 grey objects"),
    (Q("all_but", 1), {"cube"}, "all but one cube"),
    (Q("all_but", 2), {"cube"}, "all but two cubes"),
    (Q("of_the", 2, 5), {"magenta", "cube"}, "two of the five magenta cubes"),
    (Q("the", 1), {"dax", "red", "dotted", "cube"}, "the one dotted dax red cube"),  # unknown after texture
])
def test_labels(quantifier, labels, text):
    assert generate_labels(quantifier, labels) == text


def test_labels_with_pp_and_symbol_strings():
    landmark = describe("_the_1_q", {"blue", "cube"})
    assert generate_labels("_every_q", {"dotted", "cylinder"}, "left", landmark) == \
        "every dotted cylinder to the left of the one blue cube"
    behind = describe("_a_q", {"cylinder"}, "behind", describe("_both_q", {"yellow"}))
    assert generate_labels("_the_2_q", {"cube"}, "front", behind) == \
        "the two cubes in front of a cylinder behind both yellow objects"


def test_labels_without_a_known_noun_use_object():
    # symbols outside the lexicon's noun classes are modifiers; the head is then `object`
    assert generate_labels("_a_q", {"cone"}) == "a cone object"


@pytest.mark.parametrize("quantifier, labels, text", [
    (Q("the", 2), {"granny_smith"}, "the two granny smiths"),
    (Q("the", 1), {"granny_smith"}, "the one granny smith"),
    (Q("a"), {"red_delicious"}, "a red delicious"),
    (Q("every"), {"golden_delicious", "dotted"}, "every dotted golden delicious"),
    (Q("at_least", 2), {"red_delicious"}, "at least two red delicious"),
    (Q("a"), {"russet"}, "a russet"),
])
def test_fruit_lexicon(quantifier, labels, text):
    assert generate_labels(quantifier, labels, lexicon=FRUIT) == text


def test_refexpr_is_realised_literally():
    lf = RefExpr(Q("a"), X, Quantified(Q("every"), X1, And((Atom("green", (X1,)), Atom("cone", (X1,)))),
                                       And((Atom("red", (X,)), Atom("cube", (X,)), Atom("left", (X, X1))))))
    assert generate(lf) == "a red cube to the left of every green cone"
    # any variable names
    lf2 = RefExpr(Q("the", 3), Var("y"), Atom("sphere", (Var("y"),)))
    assert generate(lf2) == "the three spheres"


@pytest.mark.parametrize("lf", [
    RefExpr(Q("a"), X, Or((Atom("red", (X,)), Atom("cube", (X,))))),
    RefExpr(Q("a"), X, Atom("left", (X, X1))),
    RefExpr(Q("a"), X, Atom("granny_smith", (X,))),  # multiword symbol without a lexicon entry
    RefExpr(Q("a"), X, Atom("lens", (X,))),  # inflect reads "lens" as a plural
    RefExpr(Q("a"), X, Atom("left", (X,))),  # closed-class word
])
def test_inexpressible(lf):
    with pytest.raises(GenerationError):
        generate(lf)


def test_collision_with_multiword_noun():
    with pytest.raises(GenerationError):
        generate(Description(Q("a"), ("red", "delicious")), FRUIT)


# ---- round trip --------------------------------------------------------------------------------

BLOCKS = ["plain", "dotted", "starry", "red", "blue", "green", "yellow", "magenta", "cyan", "grey",
          "cube", "cylinder", "rectangle", "object"]
NEOLOGISMS = ["dax", "wug", "blicket", "toma", "fep", "zorb", "kiki", "bouba", "sphere", "cone", "ball"]
FRUITS = ["granny_smith", "golden_delicious", "red_delicious", "russet", "bramley", "basket", "apple"]

numbers = st.integers(min_value=0, max_value=15)
quantifiers = st.one_of(
    st.sampled_from([Q("a"), Q("every"), Q("both")]),
    st.builds(lambda k, n: Q(k, n), st.sampled_from(["the", "exactly", "at_most", "at_least", "all_but"]), numbers),
    numbers.flatmap(lambda m: st.builds(lambda n: Q("of_the", n, m), st.integers(0, m))),
)
relations = st.sampled_from(SPATIAL_RELATIONS)
negations = st.booleans()


def labels(vocabulary):
    return st.sets(st.sampled_from(vocabulary), max_size=4)


def descriptions(vocabulary, depth=3):
    leaf = st.builds(lambda q, s, n: (q, s, None, n), quantifiers, labels(vocabulary), negations)
    return st.recursive(leaf, lambda inner: st.builds(lambda q, s, r, lm, n: (q, s, (r, lm), n),
                                                      quantifiers, labels(vocabulary), relations, inner, negations),
                        max_leaves=depth)


def build(spec, lexicon):
    q, symbols, pp, negated = spec
    if pp is None:
        return describe(q, symbols, lexicon=lexicon, negated=negated)
    return describe(q, symbols, pp[0], build(pp[1], lexicon), lexicon, negated=negated)


def expected_lf(description, depth=0):
    """The LF of docs/method.md, Semantics, built independently of Description.to_refexpr ("not R" negates R's restrictor)."""
    var = Var("x" if depth == 0 else f"x{depth}")
    atoms = tuple(Atom(s, (var,)) for s in description.symbols)
    if description.landmark is None:
        rstr = atoms[0] if len(atoms) == 1 else And(atoms)
    else:
        inner = expected_lf(description.landmark, depth + 1)
        lvar = inner.var
        body = (*atoms, Atom(description.relation, (var, lvar)))
        rstr = Quantified(inner.quantifier, lvar, inner.rstr, And(body))
    return RefExpr(description.quantifier, var, Not(rstr) if description.negated else rstr)


def expected_text(description):
    """The English of a description, spelt out by hand for the blocks vocabulary (no multiword nouns)."""
    words = [*description.symbols[:-1], description.symbols[-1] + ("s" if is_plural(description.quantifier) else "")]
    det = determiner(description.quantifier)
    if det == "a":
        det = "an" if words[0][0] in "aeiou" else "a"
    text = " ".join(["not"] * description.negated + [det, *words])
    if description.landmark is None:
        return text
    phrase = {"left": "to the left of", "right": "to the right of", "front": "in front of"}.get(
        description.relation, description.relation)
    return f"{text} {phrase} {expected_text(description.landmark)}"


@settings(max_examples=300, deadline=None)
@given(descriptions(BLOCKS + NEOLOGISMS))
def test_round_trip_blocks(spec):
    lexicon = Lexicon.default("blocks")
    description = build(spec, lexicon)
    text = generate(description, lexicon)
    lf = parse_refexpr(text, lexicon)
    assert lf == expected_lf(description)
    assert generate(lf, lexicon) == text


REGULAR = ["plain", "dotted", "starry", "red", "blue", "green", "magenta", "grey", "cube", "cylinder", "rectangle",
           "dax", "wug", "blicket", "toma", "fep", "zorb", "kiki", "sphere", "cone"]  # plural: + "s", article by vowel


@settings(max_examples=200, deadline=None)
@given(descriptions(REGULAR))
def test_generated_text_is_the_expected_english(spec):
    """'not' comes first, 'above'/'below' are one word, each landmark is realised like a top-level expression."""
    description = build(spec, Lexicon.default("blocks"))
    assert generate(description) == expected_text(description)


@settings(max_examples=200, deadline=None)
@given(descriptions(FRUITS + ["red", "green", "yellow", "dotted", "shiny"]))
def test_round_trip_fruit(spec):
    description = build(spec, FRUIT)
    text = generate(description, FRUIT)
    lf = parse_refexpr(text, FRUIT)
    assert lf == expected_lf(description)
    assert generate(lf, FRUIT) == text


@settings(max_examples=200, deadline=None)
@given(quantifiers, labels(BLOCKS))
def test_labels_keep_their_symbols(quantifier, symbols):
    lf = parse_refexpr(generate_labels(quantifier, symbols))
    atoms = lf.rstr.args if isinstance(lf.rstr, And) else (lf.rstr,)
    got = {a.pred for a in atoms}
    assert got - {"object"} == symbols - {"object"}
    assert lf.quantifier == quantifier
