"""``flexbt bench words``: how many of the phrasings in a corpus parse to the steps they must give
(coverage), how many nonsense phrasings are refused with nothing run, and the parse latency."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError
from flexbt.language.lexicon import Lexicon
from flexbt.language.parse import Parse
from flexbt.language.parser import CommandParser
from flexbt.language.view import SceneView
from flexbt.scene.spec import DEFAULT_SCENE, SceneSpec, load_scene_spec
from flexbt.trees.registry import SkillRegistry

CORPUS = Path(__file__).resolve().parents[1] / "language" / "corpus.yaml"
_CONTEXT_KEYS = ("held", "at", "place")


@dataclass(frozen=True)
class Phrasing:
    """One phrasing of the corpus: its text, the steps it must give, the context it is said in."""

    text: str
    steps: tuple[str, ...]     # "navigate station_a", ...; ("stop",) for a stop
    context: dict[str, str]
    where: str


def load_corpus(path: Path = CORPUS) -> tuple[list[Phrasing], list[str]]:
    """(the phrasings with their steps, the nonsense phrasings), checked."""
    top = Section(yamlio.load(path), "corpus", str(path))
    top.check_keys(("groups", "nonsense"))
    phrasings = []
    groups = top.data.get("groups") or []
    for i, group in enumerate(groups):
        where = yamlio.where(groups, i) or str(path)
        if not isinstance(group, dict) or "steps" not in group or "said" not in group:
            raise ConfigError(f"{where}: a group has 'steps:' and 'said:' (and 'context:')")
        context = dict(group.get("context") or {})
        for key in context:
            if key not in _CONTEXT_KEYS:
                raise ConfigError(f"{where}: unknown context '{key}'; context keys are: "
                                  f"{', '.join(_CONTEXT_KEYS)}")
        steps = tuple(" ".join(s.split()) for s in str(group["steps"]).split(","))
        for text in group["said"]:
            phrasings.append(Phrasing(str(text), steps, context, where))
    nonsense = [str(t) for t in (top.data.get("nonsense") or [])]
    return phrasings, nonsense


def steps_of(parse: Parse) -> tuple[str, ...]:
    """A parse's steps as the corpus writes them."""
    if parse.stop and not parse.steps:
        return ("stop",)
    return tuple(f"{s.skill} {' '.join(str(v) for v in s.args.values())}" for s in parse.steps)


def _view(scene: SceneSpec, context: dict[str, str]) -> SceneView:
    return SceneView(scene, None, context.get("held"), context.get("at", "home"),
                     place=context.get("place"))


def bench_words(corpus: Path = CORPUS, scene: str = DEFAULT_SCENE) -> dict[str, Any]:
    spec = load_scene_spec(scene)
    parser = CommandParser(Lexicon.build(spec, set(SkillRegistry.default().skills)))
    phrasings, nonsense = load_corpus(corpus)
    correct, misses, latency = 0, [], []
    for p in phrasings:
        t0 = time.perf_counter()
        parse = parser.parse(p.text, _view(spec, p.context))
        latency.append((time.perf_counter() - t0) * 1000)
        got = steps_of(parse)
        if parse.ok and got == p.steps:
            correct += 1
        else:
            misses.append({"text": p.text, "want": list(p.steps), "got": list(got),
                           "error": parse.error or (parse.question.text if parse.question
                                                    else "")})
    rejected, accepted = 0, []
    for text in nonsense:
        parse = parser.parse(text, _view(spec, {}))
        if parse.error and not parse.steps:
            rejected += 1
        else:
            accepted.append({"text": text, "got": list(steps_of(parse))})
    return {"phrasings": len(phrasings), "correct": correct,
            "coverage": correct / max(len(phrasings), 1), "rejected_correctly": rejected,
            "nonsense": len(nonsense), "latency_ms_median": float(np.median(latency)),
            "english": sum(p.text.isascii() for p in phrasings),
            "chinese": sum(not p.text.isascii() for p in phrasings),
            "misses": misses, "nonsense_accepted": accepted}
