"""Fingerprints tell how a mission ended: the same run gives the same one, another run another."""

from flexbt.testing.fingerprint import fingerprint


def _mission(tmp_path, seconds: float):
    path = tmp_path / f"wait{seconds}.tree"
    path.write_text(f"tree:\n  sequence:\n    - move_arm: {{pose: ready}}\n"
                    f"    - wait: {{seconds: {seconds}}}\n")
    return path


def test_the_same_run_has_the_same_fingerprint(tmp_path):
    path = _mission(tmp_path, 0.2)
    assert fingerprint(path, 0) == fingerprint(path, 0)


def test_a_run_that_ends_elsewhere_has_another(tmp_path):
    assert fingerprint(_mission(tmp_path, 0.2), 0) != fingerprint(_mission(tmp_path, 0.3), 0)
