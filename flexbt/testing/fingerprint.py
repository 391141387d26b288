"""Fingerprints of how missions end: a hash of the final physics state (every joint position and
velocity, the actuator commands, the time) and of the run's outcome, per mission and seed.

A restructuring must leave them all as they were (on the same versions of MuJoCo and the rest)::

    python3 -m flexbt.testing.fingerprint --out before.json     # on the old code
    python3 -m flexbt.testing.fingerprint --check before.json   # on the new: exit 1 on a change
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from flexbt.trees.fleet_executive import executive_for
from flexbt.trees.loader import load_mission
from flexbt.trees.registry import SkillRegistry


def fingerprint(mission_path: Path, seed: int) -> str:
    """The hash of how ``mission_path`` ends at ``seed`` (16 hex digits)."""
    executive = executive_for(load_mission(mission_path, SkillRegistry.default()), seed=seed)
    result = executive.run()
    data = executive.world.data
    digest = hashlib.sha256()
    for array in (data.qpos, data.qvel, data.ctrl, np.array([data.time])):
        digest.update(np.ascontiguousarray(array).tobytes())
    digest.update(json.dumps([result.status, result.ticks, result.failures,
                              result.expectations], default=str).encode())
    executive.world.close()
    return digest.hexdigest()[:16]


def fingerprints(folder: Path, seeds: Sequence[int]) -> dict[str, str]:
    """``{"<mission>:<seed>": hash}`` for every mission directly in ``folder``."""
    return {f"{path.stem}:{seed}": fingerprint(path, seed)
            for path in sorted(folder.glob("*.tree")) for seed in seeds}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m flexbt.testing.fingerprint",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--trees", type=Path, default=Path("trees"), help="missions folder")
    parser.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 (default: 3)")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--out", type=Path, help="write the fingerprints to this JSON file")
    what.add_argument("--check", type=Path, help="compare with a file written by --out")
    args = parser.parse_args(argv)
    found = fingerprints(args.trees, range(args.seeds))
    if args.out:
        args.out.write_text(json.dumps(found, indent=1) + "\n")
        print(f"wrote {len(found)} fingerprints to {args.out}")
        return 0
    before = json.loads(args.check.read_text())
    changed = sorted(k for k in before.keys() | found.keys() if before.get(k) != found.get(k))
    for key in changed:
        print(f"changed: {key} {before.get(key)} -> {found.get(key)}")
    print(f"{len(found) - len(changed)} of {len(found)} missions end as before")
    return 1 if changed else 0


if __name__ == "__main__":
    sys.exit(main())
