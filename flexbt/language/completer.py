"""CommandCompleter: Tab completion for the shell at any position of a command, in English and
Chinese: verbs, objects, colours, classes, locations and tools from the world's lexicon (a phrase
of several words completes from its first letters: "red c" -> "red cup"), and the meta-commands
with their arguments."""

from __future__ import annotations

from collections.abc import Iterable

from prompt_toolkit.completion import CompleteEvent, Completer, Completion, PathCompleter
from prompt_toolkit.document import Document

from flexbt.language.lexicon import Lexicon

META_ARGS = {":record": ("on", "off"), ":reset": (), ":save": "path", ":listen": "path"}


def _cjk(c: str) -> bool:
    return "\u4e00" <= c <= "\u9fff"


class CommandCompleter(Completer):
    """Completes the phrase being typed from ``lexicon``, and ``meta`` commands."""

    def __init__(self, lexicon: Lexicon, meta: Iterable[str]) -> None:
        self.phrases = lexicon.words()
        self.verbs = {p for p, es in lexicon.entries.items() if any(e.kind == "verb" for e in es)}
        self.meta = sorted(meta)
        self._paths = PathCompleter(expanduser=True)

    def get_completions(self, document: Document, complete_event: CompleteEvent
                        ) -> Iterable[Completion]:
        text = document.text_before_cursor
        if text.lstrip().startswith(":"):
            yield from self._meta(document, complete_event)
            return
        yield from self.phrase_completions(text, complete_event.completion_requested)

    def phrase_completions(self, text: str, requested: bool = True) -> Iterable[Completion]:
        """Phrases that the end of ``text`` begins, longest match first; once a verb has been
        typed, the objects, places and tools before the verbs."""
        seen: set[str] = set()
        lowered = text.lower()
        said_verb = any(f" {v} " in f" {lowered} " if v.isascii() else v in lowered
                        for v in self.verbs)
        found = []
        for rank, start in enumerate(self._starts(lowered)):
            typed = lowered[start:]
            if not typed and not requested:
                continue
            for phrase in self.phrases:
                if phrase.startswith(typed) and phrase != typed and phrase not in seen:
                    seen.add(phrase)
                    verb_later = said_verb and phrase in self.verbs
                    found.append(((rank, verb_later, phrase), Completion(
                        phrase, start_position=-len(typed))))
        for _, completion in sorted(found, key=lambda f: f[0]):
            yield completion

    @staticmethod
    def _starts(text: str) -> list[int]:
        """Where the phrase being typed may begin: after a space (English) or at any Chinese
        character; the nearest first goes last, so longer phrases come first."""
        starts = [0] + [i + 1 for i, c in enumerate(text) if c == " "]
        starts += [i for i, c in enumerate(text) if _cjk(c)]
        return sorted(set(s for s in starts if s <= len(text)))

    def _meta(self, document: Document, event: CompleteEvent) -> Iterable[Completion]:
        text = document.text_before_cursor.lstrip()
        word, space, rest = text.partition(" ")
        if not space:
            for m in self.meta:
                if m.startswith(word) and m != word:
                    yield Completion(m, start_position=-len(word))
            return
        args = META_ARGS.get(word, ())
        if args == "path":
            yield from self._paths.get_completions(Document(rest, len(rest)), event)
            return
        for a in args:
            if a.startswith(rest):
                yield Completion(a, start_position=-len(rest))
