"""Domain lexicon files in kb/."""

import itl_kb
import pytest

from itl.errors import ParseError
from itl.language import Lexicon


def test_fruit_lexicon():
    lexicon = Lexicon.from_file(itl_kb.path("lexicon_fruit.pl"))
    assert lexicon.spelling("granny_smith") == ("granny", "smith")
    assert lexicon.spelling("granny_smith", plural=True) == ("granny", "smiths")
    assert lexicon.spelling("red_delicious", plural=True) == ("red", "delicious")
    assert lexicon.is_noun("russet") and lexicon.is_noun("basket")
    assert lexicon.word_class("red") == "colour"
    hit = lexicon.match(["shiny", "granny", "smiths"], 1)
    assert (hit.symbol, hit.length, hit.plural) == ("granny_smith", 2, True)
    assert lexicon.match(["granny"], 0) is None


def test_default_is_cached_and_blocks_orders_modifiers():
    assert Lexicon.default("fruit") is Lexicon.default("fruit")
    blocks = Lexicon.default()
    assert [blocks.word_class(s) for s in ("dotted", "red", "cube")] == ["texture", "colour", "shape"]


def test_unknown_domain():
    with pytest.raises(FileNotFoundError):
        Lexicon.default("nowhere")


@pytest.mark.parametrize("content", [
    "noun(a b).",  # ProbLog syntax error
    "adjective(red).",  # unknown fact
    'plural(granny_smith, "granny smiths").',  # plural without noun
    'noun(x, "the thing").',  # closed-class word in a spelling
    'noun(a, "two words").\nnoun(b, "two words").',  # ambiguous spelling
])
def test_bad_lexicon_files(tmp_path, content):
    path = tmp_path / "lexicon_bad.pl"
    path.write_text(content + "\n")
    with pytest.raises(ParseError):
        Lexicon.from_file(path)


def test_merge():
    merged = Lexicon.default("blocks").merge(Lexicon.default("fruit"))
    assert merged.word_class("dotted") == "texture"
    assert merged.spelling("granny_smith") == ("granny", "smith")
