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
            if unknown:  # every unknown word at once, each with its nearest known ones
                raise ParseError(self._unknown(unknown), *unknown)
            if not tokens:
                raise ParseError("nothing to do: say what the robot should do, e.g. 'pick up "
                                 "the red cup and put it on the tray'")
            clauses = self._clauses(tokens)
            if not clauses:
                raise ParseError("nothing to do: say what the robot should do, e.g. 'pick up "
                                 "the red cup and put it on the tray'")
            Expander(self, view, normalized, result).run(clauses)
        except ParseError as exc:
            result.error = str(exc)
            if exc.tokens:
                marks, at = "", 0
                for t in sorted(exc.tokens, key=lambda t: t.start):
                    marks += " " * (_width(normalized[:t.start]) - at) + "^" * max(1, _width(
                        t.text))
                    at = len(marks)
                result.pointer = normalized + "\n" + marks
            result.steps = []
        except Ask as ask:
            result.question = ask.question
            result.steps = []
        return result

    def _unknown(self, tokens: list[Token]) -> str:
        def one(token: Token, sep: str) -> str:
            words = [w for w in self.lexicon.words() if w.isascii() == token.text.isascii()]
            close = difflib.get_close_matches(token.text, words, n=3, cutoff=0.6)
            return f"'{token.text}'" + (f"{sep}did you mean: {', '.join(close)}?" if close
                                        else "")

        verbs = sorted({e.value for es in self.lexicon.entries.values() for e in es
                        if e.kind == "verb"})
        if len(tokens) == 1:
            words = one(tokens[0], "; ")
        else:
            words = ", ".join(f"{one(t, ' (')}" + (")" if "did you mean" in one(t, " (") else "")
                              for t in tokens)
        return (f"I did not understand {words} (I know the verbs {', '.join(verbs)}, and this "
                f"cell's objects and locations)")

    @staticmethod
    def _clauses(tokens: list[Token]) -> list[Clause]:
        clauses, current = [], Clause()
        ref: Ref | None = None
        particle = ""  # "to" or "from": which way the next location is meant
        previous = ""   # the kind of the token before
        for t in tokens:
            kind, previous = previous, t.kind
            if t.kind == "deictic" and kind == "location":
                continue  # "the tray over there": the place is named already
            if t.kind == "all" and kind in ("object", "class") and current.refs:
                continue  # "所有的盒子都": the "all" is said again
            if current.first is None:
                current.first = t
            if t.kind == "conj":
                clauses.append(current)
                current, ref, particle = Clause(), None, ""
                continue
            if t.kind in ("to", "from"):
                particle, ref = t.kind, None
                continue
            if t.kind in REF_KINDS:
                if ref is None or _closes(ref):
                    ref = Ref()
                    current.refs.append(ref)
                ref.tokens.append(t)
                continue
            ref = None
            if t.kind in ("location", "deictic"):
                default = current.destinations if t.kind == "deictic" else current.locations
                {"to": current.destinations, "from": current.sources}.get(
                    particle, default).append(t)
                particle = ""
                continue
            particle = ""
            if t.kind == "verb" and current.verb is not None and t.text == "到":
                particle = "to"  # "放置到托盘": the verb's direction, not a drive
                continue
            if t.kind == "verb":
                if current.verb is not None:  # "pick ... put ...": a new clause without "and"
                    clauses.append(current)
                    current = Clause(first=t)
                current.verb = t
            elif t.kind == "tool":
                current.tools.append(t)
        clauses.append(current)
        kept = [c for c in clauses if c.first is not None and (
            c.verb or c.refs or c.locations or c.destinations or c.sources or c.tools)]
        while len(kept) > 1 and _bare_away(kept[-1]):
            kept.pop()  # "挪到托盘上面去": the trailing 去 says "away", not "go"
        return kept


def _bare_away(clause: Clause) -> bool:
    """A clause that is only a 'go' word (去, 来) with nowhere to go."""
    return (clause.verb is not None and clause.verb.value == "go" and clause.verb.text in
            ("去", "来", "过去") and not (clause.refs or clause.locations or clause.destinations))


def _closes(ref: Ref) -> bool:
    """A reference ends at its head word (an object name, a class, a pronoun)."""
    return ref.tokens[-1].kind in ("object", "class", "pronoun")


def _prefer(kinds: set[str]) -> str:
    for kind in ("verb", "location", "object", "class", "colour", "attr", "all", "pronoun",
                 "tool", "deictic", "to", "from", "conj", "stop"):
        if kind in kinds:
            return kind
    return sorted(kinds)[0]


def _word_char(c: str) -> bool:
    return c.isascii() and (c.isalnum() or c == "'")


def _cjk(c: str) -> bool:
    return "\u4e00" <= c <= "\u9fff"


def _width(text: str) -> int:
    return sum(2 if _cjk(c) else 1 for c in text)
