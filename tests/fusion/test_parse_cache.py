from hri.interfaces import COMMAND_PARSERS
from hri.verbal.command import ParsedCommand

from evaluation.suites.fusion.parse_cache import PURE_PARSERS, CachedParser


class _Counting:
    """A parser that counts its calls (its object: the text's last word)."""

    def __init__(self):
        self.calls = []

    def parse(self, text: str) -> ParsedCommand:
        self.calls.append(text)
        return ParsedCommand(action="bring", object=text.split()[-1])


def test_cached_parser_parses_each_text_once_and_answers_as_the_parser():
    inner = _Counting()
    cached = CachedParser(inner)
    texts = ["bring me the book", "bring me the cup", "bring me the book", "bring me the book"]
    assert [cached.parse(t) for t in texts] == [inner.parse(t) for t in texts]
    assert inner.calls[:2] == texts[:2] and len(inner.calls) == 2 + len(texts)  # two cached parses, then the direct ones


def test_cached_builtin_parser_reads_as_the_parser_itself():
    assert set(PURE_PARSERS) <= set(COMMAND_PARSERS.names())
    rules = COMMAND_PARSERS.create("rules")
    cached = CachedParser(rules)
    for text in ("put the small red cup on the left", "", "give me that"):
        assert cached.parse(text) == rules.parse(text) == cached.parse(text)
