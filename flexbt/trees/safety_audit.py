"""SafetyAudit: checks the safety layer against the simulator's truth, every tick.

The monitor sees people only through its scanner; the audit knows where every person's capsules
are and counts a violation when, at a tick:

- **separation**: the robot moves (any point faster than 10 mm/s) and a person's body is nearer to
  it than the robot needs to stop before reaching them, should they walk at it at 1.6 m/s: the
  monitor's own stopping time and distance at the override now, plus the reaction time unless a
  stop is already under way (S_p without the terms for what the scanner cannot know: C and Z_d);
- **reduced speed**: the monitor holds the reduced-speed zone, its override has settled, and a
  point of the robot moves faster than ISO 10218-1's 250 mm/s (2 % for the measurement);
- **force**: a contact between robot and person pushes harder than ISO/TS 15066 Annex A allows for
  the body region touched (quasi-static limits: the stricter).

Distances are between the person's capsules and the robot's collision shapes' bounding spheres: a
lower bound of the true gap, so an audit errs toward finding violations.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from flexbt.events import SafetyEvent
from flexbt.safety import SafetyOptions, install_safety
from flexbt.safety.monitor import SafetyMonitor
from flexbt.safety.regions import body_region_limits
from flexbt.sim.people import PART_REGIONS
from flexbt.sim.world import World

MOVING = 0.01          # m/s: slower than this, a robot is standing
SPEED_TOLERANCE = 1.02


def install_audited(world: World, options: SafetyOptions | None,
                    observers: list[Any]) -> SafetyAudit | None:
    """Speed and separation monitoring wherever people walk the cell (or as ``options`` say),
    and its audit among ``observers``; None where it is off (or already there: a shell's world
    goes on)."""
    options = options or (SafetyOptions() if world.people is not None else None)
    if options is None or options.mode == "off" or world.monitors:
        return None
    audit = SafetyAudit(world, install_safety(world, options))
    observers.append(audit)
    return audit


class SafetyAudit:
    """An executive observer: violations, true margins and contact forces over a run."""

    def __init__(self, world: World, monitors: dict[str, SafetyMonitor]) -> None:
        self.world, self.monitors = world, monitors
        m = world.model
        self._person = [g for g in range(m.ngeom) if m.geom(g).name.startswith("person/")]
        self._half = m.geom_size[self._person, 1]
        self._radius = m.geom_size[self._person, 0]
        self._is_person = np.zeros(m.ngeom, bool)
        self._is_person[self._person] = True
        self._region = {g: PART_REGIONS[m.geom(g).name.rsplit("/", 1)[1]] for g in self._person}
        self._limits = body_region_limits()
        self._robot_of = {g: name for name, mon in monitors.items() for g in mon.robot.geoms()}
        self.violations: list[dict[str, Any]] = []
        self.kinds = {"separation": 0, "reduced speed": 0, "force": 0}
        self.min_margin_m = math.inf
        self.max_contact_force_n = 0.0
        self.max_reduced_speed_mps = 0.0

    def __call__(self, executive: Any) -> None:
        if not self._person:
            return
        for name, monitor in self.monitors.items():
            self._separation(name, monitor)
            self._reduced(name, monitor)
        self._contacts()

    def _gap(self, monitor: SafetyMonitor) -> float:
        """The smallest gap between a person's shapes and the robot's, exact (MuJoCo's geom
        distance), for the pairs whose bounding spheres could hold it, nearest first."""
        m, d = self.world.model, self.world.data
        geoms = monitor.robot.geoms()
        centres, rb = d.geom_xpos[geoms], m.geom_rbound[geoms]
        axis = d.geom_xmat[self._person].reshape(-1, 3, 3)[:, :, 2]
        a = d.geom_xpos[self._person] - self._half[:, None] * axis   # capsule ends, p x 3
        ab = 2 * self._half[:, None] * axis
        rel = centres[None, :, :] - a[:, None, :]                     # p x g x 3
        t = np.clip(np.einsum("pgk,pk->pg", rel, ab) /
                    np.maximum(np.einsum("pk,pk->p", ab, ab), 1e-12)[:, None], 0.0, 1.0)
        gap = np.linalg.norm(rel - t[:, :, None] * ab[:, None, :], axis=2)
        bound = gap - rb[None, :] - self._radius[:, None]             # a lower bound per pair
        best = math.inf
        for flat in np.argsort(bound, axis=None):
            i, j = divmod(int(flat), len(geoms))
            if bound[i, j] >= best:
                break
            best = min(best, mujoco.mj_geomDistance(m, d, self._person[i], geoms[j],
                                                    min(best, 10.0), None))
        return float(best)

    def _separation(self, name: str, monitor: SafetyMonitor) -> None:
        if monitor.speed <= MOVING:
            return
        gap = self._gap(monitor)
        p = monitor.params
        # stopping as the monitor models it, from the faster of the speed measured now and the
        # one the override is heading for
        s = max(monitor.override_at(monitor.speed), monitor.override.target)
        stop_time, stop_distance = monitor.stopping(s)
        reacting = monitor.override.target > 0  # not yet told to stop
        need = p.human_speed * (stop_time + (p.reaction_time if reacting else 0.0)) + \
            stop_distance + (monitor.speed * p.reaction_time if reacting else 0.0)
        margin = gap - need
        self.min_margin_m = min(self.min_margin_m, margin)
        if margin < 0:
            self._violate("separation", name, f"a person {gap:.3f} m from {name} moving at "
                          f"{monitor.speed:.3f} m/s, which needs {need:.3f} m to stop")

    def _reduced(self, name: str, monitor: SafetyMonitor) -> None:
        now = self.world.time
        if monitor.zone != "reduced" or not monitor.in_force(now):
            return
        self.max_reduced_speed_mps = max(self.max_reduced_speed_mps, monitor.speed)
        limit = monitor.options.reduced_speed
        if monitor.speed > limit * SPEED_TOLERANCE:
            self._violate("reduced speed", name, f"a point of {name} at {monitor.speed:.3f} m/s "
                          f"in the reduced-speed zone (limit {limit} m/s)")

    def _contacts(self) -> None:
        m, d = self.world.model, self.world.data
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            person = g1 if self._is_person[g1] else g2 if self._is_person[g2] else -1
            other = g2 if person == g1 else g1
            if person < 0 or other not in self._robot_of:
                continue
            mujoco.mj_contactForce(m, d, i, force)
            newtons = abs(float(force[0]))
            self.max_contact_force_n = max(self.max_contact_force_n, newtons)
            region = self._region[person]
            limit = self._limits[region]["quasi_static_n"]
            self.world.events.emit(SafetyEvent(self.world.time, self._robot_of[other], "contact",
                                               "", 0.0, 0.0, 0.0, 0.0,
                                               f"{region}: {newtons:.1f} N (limit {limit} N)"))
            if newtons > limit:
                self._violate("force", self._robot_of[other], f"{newtons:.1f} N on a person's "
                              f"{region.replace('_', ' ')} (ISO/TS 15066 limit {limit} N)")

    def _violate(self, kind: str, robot: str, text: str) -> None:
        self.kinds[kind] += 1
        if len(self.violations) < 20:
            self.violations.append({"kind": kind, "robot": robot,
                                    "time": round(self.world.time, 3), "detail": text})
            self.world.events.emit(SafetyEvent(self.world.time, robot, "violation", "", 0.0,
                                               0.0, 0.0, 0.0, f"{kind}: {text}"))

    @property
    def count(self) -> int:
        return sum(self.kinds.values())

    def failures(self) -> list[dict[str, str]]:
        """A run's failure for its first violation (failure class ``safety violation``)."""
        if not self.violations:
            return []
        v = self.violations[0]
        return [{"node": "safety", "reason": f"safety violation: {v['detail']} "
                 f"({self.count} in all)", "time": f"{v['time']:.2f}"}]

    def to_json(self) -> dict[str, Any]:
        stats = {name: mon.stats.to_json() for name, mon in self.monitors.items()}
        return {"violations": self.count, "by_kind": dict(self.kinds),
                "first": self.violations[:3],
                "min_true_margin_m": None if math.isinf(self.min_margin_m)
                else round(self.min_margin_m, 4),
                "max_contact_force_n": round(self.max_contact_force_n, 2),
                "max_reduced_speed_mps": round(self.max_reduced_speed_mps, 4),
                "robots": stats}
