"""Voice, offline: pocketsphinx decodes a WAV file with a JSGF grammar made from the same
vocabulary the parser uses (English; no Chinese acoustic model is available offline).

A fresh decoder per utterance (a reused one drifts); the transcript is returned for the caller to
show before anything runs.
"""

from __future__ import annotations

import re
import wave
from pathlib import Path

import numpy as np

from flexbt.errors import FlexbtError
from flexbt.language.intents import INTENTS
from flexbt.language.lexicon import Lexicon

RATE = 16000
LETTERS = {"a": "EY", "b": "B IY", "c": "S IY", "d": "D IY"}


def grammar(lexicon: Lexicon) -> str:
    """A JSGF grammar of English commands over this world's vocabulary, one rule per intent
    (the decoding process drops the alternatives with a word its dictionary lacks)."""
    scene = lexicon.scene
    colours, classes = set(), set()
    if scene is not None and scene.objects is not None:
        for spec in scene.objects.objects.values():
            colours.add(spec.colour)
            classes.add(spec.cls)
    plurals = {c + ("es" if c.endswith("x") else "s") for c in classes}
    locations = sorted({p for p, es in lexicon.entries.items() if p.isascii()
                        and "_" not in p and all(e.kind == "location" for e in es)
                        and len(es) == 1})

    def alt(phrases) -> str:
        return " | ".join(sorted(phrases))

    # the common verbs only, each with its few phrases: a small grammar is recognised far more
    # reliably
    spoken = [i for i in INTENTS.values() if i.spoken and i.name in lexicon.verbs_available]
    intents = [i.name for i in spoken]
    lines = [f"<{i.name}> = {f'<v_{i.name}> {i.spoken_rule}'.strip()};\n"
             f"<v_{i.name}> = {alt(i.spoken)};" for i in spoken]
    return f"""#JSGF V1.0;
grammar flexbt;
public <command> = [please] <clause> [(and | then | and then) <clause>];
<clause> = {" | ".join(f"<{i}>" for i in intents)};
{chr(10).join(lines)}
<object> = the [{alt(a for a in ("left", "right", "small", "big"))}] [<colour>] <class>
         | the <colour> one | it | them | all the [<colour>] <plural>;
<colour> = {alt(colours)};
<class> = {alt(classes)};
<plural> = {alt(plurals)};
<place> = [the] ( {alt(locations)} );
"""


def read_wav(path: str | Path) -> np.ndarray:
    """16-bit PCM samples at 16 kHz, mono (other rates are resampled; stereo is averaged)."""
    path = Path(path)
    if not path.is_file():
        raise FlexbtError(f"{path}: no such audio file")
    try:
        with wave.open(str(path), "rb") as w:
            rate, channels, width = w.getframerate(), w.getnchannels(), w.getsampwidth()
            raw = w.readframes(w.getnframes())
    except (wave.Error, EOFError) as exc:
        raise FlexbtError(f"{path}: not a WAV file ({exc})") from None
    if width != 2:
        raise FlexbtError(f"{path}: {8 * width}-bit audio; give 16-bit PCM (e.g. sox IN -b 16 "
                          f"OUT.wav)")
    samples = np.frombuffer(raw, dtype="<i2").astype(np.float64)
    if channels > 1:
        samples = samples.reshape(-1, channels).mean(axis=1)
    if rate != RATE and samples.size:
        t = np.arange(0, samples.size * RATE / rate) * rate / RATE
        samples = np.interp(t, np.arange(samples.size), samples)
    return np.clip(samples, -32768, 32767).astype("<i2")


def transcribe(path: str | Path, lexicon: Lexicon) -> str:
    """The command said in a WAV file. Decoded in a fresh interpreter: a process that has
    rendered images (Mesa changes the floating-point mode) decodes worse."""
    import subprocess
    import sys
    import tempfile

    try:
        import pocketsphinx  # noqa: F401 (only to say clearly that it is missing)
    except ImportError:
        raise FlexbtError("voice needs pocketsphinx: pip install 'flexbt[voice]'") from None
    samples = read_wav(path)
    if samples.size < RATE // 10:
        raise FlexbtError(f"{path}: too short to hold a command")
    with tempfile.TemporaryDirectory() as tmp:
        pcm, jsgf = Path(tmp) / "audio.pcm", Path(tmp) / "grammar.jsgf"
        pcm.write_bytes(samples.tobytes())
        jsgf.write_text(grammar(lexicon), encoding="utf-8")
        proc = subprocess.run([sys.executable, "-m", "flexbt.language.voice", str(pcm),
                               str(jsgf)], capture_output=True, text=True, timeout=120)
    if proc.returncode != 0:
        raise FlexbtError(f"{path}: speech decoding failed: {proc.stderr.strip()[-300:]}")
    text = proc.stdout.strip()
    if not text:
        raise FlexbtError(f"{path}: no command was recognised (speak one of the commands the "
                          f"shell completes, in English)")
    return text


def _decode(pcm: Path, jsgf: Path) -> str:
    import pocketsphinx

    pocketsphinx.set_loglevel("FATAL")
    config = pocketsphinx.Config()
    config["logfn"] = "/dev/null"
    decoder = pocketsphinx.Decoder(config)
    for letter, phones in LETTERS.items():  # "station a" is said "ay", not "uh"
        decoder.add_word(f"{letter}(9)", phones, False)
    # the grammar was written with every word allowed: keep only what the dictionary knows
    text = jsgf.read_text(encoding="utf-8")

    def keep(line: str) -> str:
        if "=" not in line or line.startswith(("#", "grammar", "public")):
            return line
        head, body = line.split("=", 1)
        alts = [a for a in body.rstrip().rstrip(";").split("|")
                if all(decoder.lookup_word(w) is not None or w.startswith("<")
                       or w in "[]()" for w in re.findall(r"<[^>]+>|[^\s\[\]()]+", a))]
        return head + "=" + "|".join(alts) + (";" if line.rstrip().endswith(";") else "")

    decoder.add_jsgf_string("commands", "\n".join(keep(x) for x in text.splitlines()))
    decoder.activate_search("commands")
    samples = np.frombuffer(pcm.read_bytes(), dtype="<i2")
    pad = np.zeros(RATE // 2, dtype="<i2")  # silence around it: the last word gets its end
    decoder.start_utt()
    decoder.process_raw(np.concatenate([pad, samples, pad]).tobytes(), full_utt=True)
    decoder.end_utt()
    hyp = decoder.hyp()
    return "" if hyp is None else hyp.hypstr.strip()


if __name__ == "__main__":
    import sys

    print(_decode(Path(sys.argv[1]), Path(sys.argv[2])))
