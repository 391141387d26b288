"""Lexicon: the closed vocabulary of one world, built from the skill registry, the object database
and the scene's locations (plus the few function words of each language).

Every entry maps a phrase (lower case; Chinese as written) to a token kind and value. Nothing here
names a particular object or location: those come from the scene.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from flexbt.language.intents import INTENTS
from flexbt.scene.spec import SceneSpec

COLOUR_ZH = {"red": ("红色", "红"), "green": ("绿色", "绿"), "blue": ("蓝色", "蓝"),
             "yellow": ("黄色", "黄"), "orange": ("橙色", "橙", "橘色"), "white": ("白色", "白"),
             "black": ("黑色", "黑"), "purple": ("紫色", "紫"), "grey": ("灰色", "灰")}
CLASS_WORDS = {"cup": ("cups", "mug", "mugs", "杯子", "杯"),
               "box": ("boxes", "block", "blocks", "cube", "cubes", "盒子", "方块", "箱子"),
               "cylinder": ("cylinders", "can", "cans", "圆柱体", "圆柱", "罐子")}
ANY_CLASS = ("object", "objects", "thing", "things", "part", "parts", "one", "ones", "item",
             "东西", "物体", "零件", "物品")
ATTRS = {"left": ("left", "leftmost", "左边", "左"), "right": ("right", "rightmost", "右边", "右"),
         "small": ("small", "smaller", "smallest", "little", "小"),
         "big": ("big", "bigger", "biggest", "large", "larger", "largest", "tall", "大")}
ALL = ("all of", "all", "every", "each", "所有的", "所有", "全部", "都")
PRONOUNS = ("it", "them", "that one", "that", "this one", "它们", "它", "那个", "这个")
CONJ = ("and then", "after that", "and", "then", "afterwards", "然后", "接着", "之后", "再", "并且",
        "并", ",", ";", "，", "；", "。", ".", "?", "!", "？", "！", "和", "跟", "与", "以及",
        "还有")
# particles that say which way a location is meant: where a thing goes, and where it comes from
TO_WORDS = ("to", "into", "onto", "towards", "over to", "down to", "->", "→", "进", "至", "往")
FROM_WORDS = ("from", "out of", "off of", "从")
# deictic words, resolved in context: here (where the robot stands), there (the place named last)
DEICTIC = {"here": ("here", "over here", "这里", "这儿", "这边"),
           "there": ("there", "over there", "那里", "那儿", "那边")}
STOP_WORDS = ("please", "could you", "could", "would you", "would", "can you", "can", "will you",
              "kindly", "robot", "hey", "now", "the", "a", "an", "me", "for", "of", "up",
              "on", "in", "at", "near", "over", "you", "off", "down", "away", "just",
              "thanks", "thank you", "i", "want", "need", "lets", "let's", "back", "again",
              "i'd like you to", "i would like you to", "i'd like", "i would like",
              "would you mind", "do you mind", "i need you to", "i want you to", "go ahead and",
              "be so kind as to", "will you please", "would you please", "could you please",
              "quickly", "carefully", "gently", "right now", "asap", "for me", "ok", "okay",
              "hi", "hello", "then please", "now please", "as well", "too", "also", "that's all",
              "请", "帮我", "帮忙", "麻烦", "你", "能", "可以", "一下", "把", "将", "的", "上面",
              "上", "里面", "里", "中", "吧", "呢", "吗", "啊", "个", "在", "给", "我",
              "谢谢", "好", "为", "成", "：", ":", "、", "position", "area", "where is",
              "where's", "have a look", "take a look", "is", "are", "does", "do", "快", "快点",
              "赶快", "工具",
              "麻烦你", "请你", "能不能", "能否", "可不可以", "帮个忙", "谢谢你", "好吗", "好不好",
              "行吗", "一下子", "赶紧", "马上", "小心地", "轻轻地", "你好", "去把", "来", "过来",
              "了", "下来", "起来", "一个", "那", "这")
LOCATION_ZH = {"station": ("工位", "工作台", "站"), "tray": ("托盘",), "shelf": ("货架", "架子"),
               "bin": ("料箱", "箱"), "home": ("原点", "起点", "家", "初始位置")}
# whole names that have a Chinese name of their own (not made of their parts')
NAME_ZH = {"tool_stand": ("工具架", "工具台", "换刀台", "工具站")}
NAME_EN = {"tool_stand": ("stand", "tool rack", "tool changer")}
LEVEL_WORDS = {"low": ("low", "lower", "bottom", "下层", "下"), "high": ("high", "upper", "top",
                                                                          "上层")}
TOOL_WORDS = {"gripper": ("gripper", "jaws", "parallel gripper", "fingers", "夹爪", "抓手",
                          "手爪", "夹子"),
              "suction": ("suction", "suction cup", "suction tool", "suction gripper", "vacuum",
                          "vacuum gripper", "vacuum tool", "吸盘", "真空吸盘", "吸嘴")}


@dataclass(frozen=True)
class Entry:
    """What a phrase means: its kind and value."""

    kind: str    # verb, object, class, colour, location, attr, all, pronoun, conj, stop, tool,
    #              to, from (particles), deictic
    value: str


@dataclass
class Lexicon:
    """Phrase -> meanings, for one world (its skills, objects, locations and tools)."""

    entries: dict[str, list[Entry]] = field(default_factory=dict)
    verbs_available: set[str] = field(default_factory=set)
    scene: SceneSpec | None = None

    def add(self, phrase: str, kind: str, value: str) -> None:
        phrase = normalize(phrase)
        if not phrase:
            return
        bucket = self.entries.setdefault(phrase, [])
        entry = Entry(kind, value)
        if entry not in bucket:
            bucket.append(entry)

    @property
    def phrases(self) -> list[str]:
        return sorted(self.entries, key=len, reverse=True)

    def chinese(self, kind: str, value: str) -> list[str]:
        """The Chinese phrases that name only ``value`` (a location, a tool): those with its
        usual word (工位, 托盘, 吸盘, ...) first, then the shortest; letters in capitals."""
        usual = {*(ws[0] for ws in LOCATION_ZH.values()), *(ws[0] for ws in NAME_ZH.values()),
                 *(next(w for w in ws if not w.isascii()) for ws in TOOL_WORDS.values())}
        found = [p for p, es in self.entries.items() if not p.isascii()
                 and es == [Entry(kind, value)] and not re.search("[a-z]{2,}", p)]
        found.sort(key=lambda p: (not any(u in p for u in usual), len(p), p))
        return [p.upper() for p in found]

    def words(self) -> list[str]:
        """The vocabulary (for completion, suggestions and the speech grammar)."""
        return sorted(p for p, es in self.entries.items() if any(e.kind != "stop" for e in es))

    @classmethod
    def build(cls, scene: SceneSpec, skills: set[str]) -> Lexicon:
        lex = cls(scene=scene)
        for intent in INTENTS.values():
            if intent.skill and intent.skill not in skills:
                continue  # a verb whose skill is not registered is not understood
            lex.verbs_available.add(intent.name)
            for p in intent.phrases:
                lex.add(p, "verb", intent.name)
        db = scene.objects
        if db is not None:
            colours = {o.colour for o in db.objects.values()}
            classes = {o.cls for o in db.objects.values()}
            for name in db.objects:
                lex.add(name, "object", name)
                lex.add(name.replace("_", " "), "object", name)
            for c in colours:
                lex.add(c, "colour", c)
                for zh in COLOUR_ZH.get(c, ()):
                    lex.add(zh, "colour", c)
            for c in classes:
                lex.add(c, "class", c)
                for w in CLASS_WORDS.get(c, ()):
                    lex.add(w, "class", c)
            for w in ANY_CLASS:
                lex.add(w, "class", "*")
        for name in scene.locations:
            for phrase in location_phrases(name):
                lex.add(phrase, "location", name)
        for attr, words in ATTRS.items():
            for w in words:
                lex.add(w, "attr", attr)
        if scene.tools is not None:
            for tool in scene.tools.names:
                for w in (tool, *TOOL_WORDS.get(tool, ())):
                    lex.add(w, "tool", tool)
        for kind, words in (("all", ALL), ("pronoun", PRONOUNS), ("conj", CONJ),
                            ("stop", STOP_WORDS), ("to", TO_WORDS), ("from", FROM_WORDS)):
            for w in words:
                lex.add(w, kind, w)
        for value, words in DEICTIC.items():
            for w in words:
                lex.add(w, "deictic", value)
        return lex


def normalize(text: str) -> str:
    text = text.lower().replace("_", " ").replace("-", " ").replace("’", "'")
    return re.sub(r"\s+", " ", text).strip()


def location_phrases(name: str) -> list[str]:
    """'station_a' -> station a, station_a, a station, 工位a, a站, ...; 'shelf_low' -> low shelf,
    bottom shelf, 下层货架, ...; a bare group word ('station', 'shelf') is added too, and names
    every location it starts (so that 'the shelf' is asked about)."""
    parts = name.split("_")
    out = [name, " ".join(parts), *NAME_ZH.get(name, ()), *NAME_EN.get(name, ())]
    head, rest = parts[0], parts[1:]
    zh_heads = LOCATION_ZH.get(head, ())
    out.append(head)
    out += list(zh_heads)
    if rest:
        tail = " ".join(rest)
        levels = next((ws for lv, ws in LEVEL_WORDS.items() if tail == lv), ())
        for word in (tail, *levels):
            if word.isascii() and len(word) > 1:  # not "a station": "a" is an article
                out += [f"{word} {head}", f"{head} {word}"]
            for zh in zh_heads:
                out += [f"{zh}{word}"] if word.isascii() else [f"{word}{zh}", f"{zh}{word}"]
        if len(tail) == 1 and tail != "a":  # "b station" ("a station" is an article)
            out.append(f"{tail} {head}")
        if len(tail) == 1:  # "a站", "a号工位"
            for zh in zh_heads:
                out += [f"{tail}{zh}", f"{tail}号{zh}"]
    return list(dict.fromkeys(out))
