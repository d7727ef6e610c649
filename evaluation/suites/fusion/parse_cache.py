"""`CachedParser`: the fusion suite's command parser, parsing each text once per worker.

A worker parses the same texts again and again: each end-to-end case parses its transcript (in
`hri.Pipeline.step`) and its command's text (the row's ``got_from_text``), and most transcripts
are the command's text; the paper's scenarios parse theirs. Development population, seed 1 (83
cases, `hri eval --suite fusion --jobs 1`): 154 parses of 27 distinct texts; the suite's CPU 67.9 ->
39.0 s (the Bi-LSTM ensemble on torch's default threads), every row the same.
"""

from __future__ import annotations

from hri.interfaces import call_parser

# The built-in parsers (`hri list`): a parse depends on the text alone, so a cached one is the same.
PURE_PARSERS = ("bilstm", "rules")


class CachedParser:
    """A `hri.interfaces.CommandParser` answering a text parsed before with that parse (a frozen
    `hri.verbal.command.ParsedCommand`), else the wrapped ``parser``'s. Use it only for a parser
    whose parse depends on the text alone (`PURE_PARSERS`)."""

    def __init__(self, parser):
        self.parser = parser
        self._parsed: dict = {}

    def parse(self, text: str):
        if text not in self._parsed:
            self._parsed[text] = call_parser(self.parser, text)
        return self._parsed[text]
