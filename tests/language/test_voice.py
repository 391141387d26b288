"""Spoken commands: WAV files made with espeak-ng, decoded offline with the world's grammar."""

import json
import shutil
import subprocess

import pytest

from flexbt.cli import main

pytest.importorskip("pocketsphinx")
pytestmark = pytest.mark.skipif(shutil.which("espeak-ng") is None or shutil.which("sox") is None,
                                reason="needs espeak-ng and sox (.ci/run installs them)")


def speak(text, path):
    raw = path.with_suffix(".raw.wav")
    subprocess.run(["espeak-ng", "-s", "150", "-w", str(raw), text], check=True)
    subprocess.run(["sox", "-R", str(raw), "-r", "16000", "-c", "1", "-b", "16", str(path)],
                   check=True)
    return path


@pytest.mark.parametrize(("said", "skills"), [
    ("pick up the blue cup", ["navigate", "perceive", "grasp"]),
    ("bring me the green box", ["navigate", "perceive", "grasp", "navigate"]),
    ("inspect the yellow box", ["navigate", "perceive", "inspect"]),
    ("find the orange cylinder", ["navigate", "perceive"]),
    ("go to the tray", ["navigate"]),
    ("go to the low shelf", ["navigate"]),
])
def test_spoken_commands_parse_to_steps(said, skills, tmp_path, capsys):
    wav = speak(said, tmp_path / "c.wav")
    assert main(["do", "--audio", str(wav), "--dry-run", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["transcript"] == said
    assert [s["skill"] for s in out["steps"]] == skills


def test_not_a_wav_file_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "x.wav"
    bad.write_text("hello")
    assert main(["do", "--audio", str(bad), "--dry-run"]) == 2
    assert "not a WAV file" in capsys.readouterr().err
