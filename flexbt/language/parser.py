"""Parser: text (English or simplified Chinese) to skill steps, over a closed vocabulary.

Text is cut into the lexicon's phrases (longest first; Chinese needs no spaces), the phrases
into clauses ("and", "then", "然后", "再", ...), and each clause into a verb, object references
(name, colour, class, size or side, "all", "it") and locations. References are resolved against
the world's objects; an ambiguous one becomes a question, an unknown word an error that points at
it. Nothing is guessed, and nothing runs unless the whole text parsed.
"""

from __future__ import annotations

import difflib

from flexbt.language.expander import Expander
from flexbt.language.lexicon import Lexicon, normalize
from flexbt.language.parse import Ask, Clause, Parse, ParseError, Ref, Token, WorldView

REF_KINDS = ("object", "colour", "class", "attr", "all", "pronoun")


class CommandParser:
    """Text to a :class:`~flexbt.language.parse.Parse`, over one world's lexicon."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self._by_first: dict[str, list[str]] = {}
        for phrase in lexicon.phrases:
            self._by_first.setdefault(phrase[0], []).append(phrase)

    # --- tokens ----------------------------------------------------------------------------------
    def tokenize(self, text: str) -> tuple[str, list[Token]]:
        s = normalize(text)
        tokens: list[Token] = []
        i = 0
        while i < len(s):
            if s[i] == " ":
                i += 1
                continue
            phrase = self._match(s, i)
            if phrase:
                entries = self.lexicon.entries[phrase]
                kinds = {e.kind for e in entries}
                kind = entries[0].kind if len(kinds) == 1 else _prefer(kinds)
                values = tuple(e.value for e in entries if e.kind == kind)
                if kind != "stop":
                    tokens.append(Token(kind, values, phrase, i, i + len(phrase)))
                i += len(phrase)
                continue
            j = i + 1
            if _word_char(s[i]):
                while j < len(s) and _word_char(s[j]):
                    j += 1
            elif _cjk(s[i]):
                while j < len(s) and _cjk(s[j]) and not self._match(s, j):
                    j += 1
            else:  # punctuation the lexicon does not know: ignore
                i = j
                continue
            tokens.append(Token("unknown", (s[i:j],), s[i:j], i, j))
            i = j
        return s, tokens

    def _match(self, s: str, i: int) -> str:
        for phrase in self._by_first.get(s[i], ()):
            if s.startswith(phrase, i):
                end = i + len(phrase)
                if _word_char(phrase[-1]) and end < len(s) and _word_char(s[end]):
                    continue  # "cup" must not match the start of "cupboard"
                if _word_char(phrase[0]) and i > 0 and _word_char(s[i - 1]):
                    continue
                return phrase
        return ""

    # --- parse -----------------------------------------------------------------------------------
    def parse(self, text: str, view: WorldView) -> Parse:
        normalized, tokens = self.tokenize(text)
        result = Parse(text)
        try:
            unknown = [t for t in tokens if t.kind == "unknown"]
            if unknown:
                raise ParseError(self._unknown(unknown[0]), unknown[0])
            if not tokens:
                raise ParseError("nothing to do: say what the robot should do, e.g. 'pick up "
                                 "the red cup and put it on the tray'")
            clauses = self._clauses(tokens)
            Expander(self, view, normalized, result).run(clauses)
        except ParseError as exc:
            result.error = str(exc)
            if exc.token is not None:
                t = exc.token
                result.pointer = normalized + "\n" + " " * _width(normalized[:t.start]) + \
                    "^" * max(1, _width(t.text))
            result.steps = []
        except Ask as ask:
            result.question = ask.question
            result.steps = []
        return result

    def _unknown(self, token: Token) -> str:
        words = [w for w in self.lexicon.words() if w.isascii() == token.text.isascii()]
        close = difflib.get_close_matches(token.text, words, n=3, cutoff=0.6)
        hint = f"; did you mean: {', '.join(close)}?" if close else ""
        verbs = sorted({e.value for es in self.lexicon.entries.values() for e in es
                        if e.kind == "verb"})
        return (f"I did not understand '{token.text}'{hint} (I know the verbs "
                f"{', '.join(verbs)}, and this cell's objects and locations)")

    @staticmethod
    def _clauses(tokens: list[Token]) -> list[Clause]:
        clauses, current = [], Clause()
        ref: Ref | None = None
        for t in tokens:
            if current.first is None:
                current.first = t
            if t.kind == "conj":
                clauses.append(current)
                current, ref = Clause(), None
                continue
            if t.kind in REF_KINDS:
                if ref is None or _closes(ref):
                    ref = Ref()
                    current.refs.append(ref)
                ref.tokens.append(t)
                continue
            ref = None
            if t.kind == "verb":
                if current.verb is not None:  # "pick ... put ...": a new clause without "and"
                    clauses.append(current)
                    current = Clause(first=t)
                current.verb = t
            elif t.kind == "location":
                current.locations.append(t)
            elif t.kind == "tool":
                current.tools.append(t)
        clauses.append(current)
        return [c for c in clauses if c.first is not None and (c.verb or c.refs or c.locations
                                                                or c.tools)]


def _closes(ref: Ref) -> bool:
    """A reference ends at its head word (an object name, a class, a pronoun)."""
    return ref.tokens[-1].kind in ("object", "class", "pronoun")


def _prefer(kinds: set[str]) -> str:
    for kind in ("verb", "location", "object", "class", "colour", "attr", "all", "pronoun",
                 "tool", "conj", "stop"):
        if kind in kinds:
            return kind
    return sorted(kinds)[0]


def _word_char(c: str) -> bool:
    return c.isascii() and (c.isalnum() or c == "'")


def _cjk(c: str) -> bool:
    return "\u4e00" <= c <= "\u9fff"


def _width(text: str) -> int:
    return sum(2 if _cjk(c) else 1 for c in text)
