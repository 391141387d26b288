"""perceive: look for an object (by name, or by class and colour) with a camera."""

from __future__ import annotations

from flexbt.skill import MotionStatus, Param, Skill, Status, arm_to

_SETTLE = 0.5  # s for the head to reach its tilt before the picture
_CLEAR = 0.05  # rad: the arm is out of the head camera's view this close to its look pose


class Perceive(Skill):
    """The ``perceive`` skill: look for an object by name, or by class and colour; updates the world
    model."""

    NAME = "perceive"
    DOC = "look for an object by name, or by class and colour; updates the world model"
    PARAMS = (Param("object", str, "", "an object's name (red_cup)", names="object"),
              Param("cls", str, "", "a class (cup, box, cylinder)", names="class"),
              Param("colour", str, "", "a colour (red, blue, ...)", names="colour"),
              Param("camera", str, "head", "the camera to look with", names="camera"),
              Param("tilt", float, 0.8, "head tilt for the picture (rad)"),
              Param("as", str, "", "blackboard key to write the found object's name to"))
    TIME_LIMIT = 10.0
    WRITES = ("as",)

    def start(self) -> None:
        self.arm = None
        self.reason = ""
        self.aimed_at = self.ctx.time
        spec = self.ctx.robot.spec
        if spec.head is None or self.params["camera"] != "head":
            return
        self.ctx.robot.set_head(0.0, self.params["tilt"])
        if "look" in spec.named_poses:  # fold the arm out of the head camera's view
            self.arm, reason = arm_to(self.ctx, "look", _CLEAR)
            if reason:
                self.reason = f"cannot clear the arm from the view: {reason}"
            elif self.arm is not None:
                self.feedback_message = "clearing the arm from the view"

    def step(self) -> Status:
        if self.ctx.perception is None:
            return self.fail("this scene has no object database to perceive with")
        if self.reason:
            return self.fail(self.reason)
        if self.arm is not None:
            if self.arm.status == MotionStatus.RUNNING:
                return Status.RUNNING
            if self.arm.status != MotionStatus.SUCCEEDED:
                return self.fail(f"clearing the arm failed: {self.arm.reason}")
            self.arm, self.aimed_at = None, self.ctx.time
        if self.ctx.time - self.aimed_at < _SETTLE:
            return Status.RUNNING
        p = self.params
        look = self.ctx.perception.look(p["camera"])
        found = self.ctx.perception.world_model.find(p["object"] or None, p["cls"] or None,
                                                     p["colour"] or None)
        fresh = [o for o in found if o.time >= look.image.time]
        if not fresh:
            return self.fail(self.ctx.perception.missing(
                p["camera"], p["object"] or None, p["cls"] or None, p["colour"] or None)
                + self._unidentified(look.detections))
        names = ", ".join(o.name for o in fresh)
        self.feedback_message = f"found {names}"
        if p["as"]:  # the best one, for later skills to read as "{key}"
            best = max(fresh, key=lambda o: o.confidence)
            self.write(p["as"], best.name)
        return Status.SUCCESS

    def _unidentified(self, detections: list) -> str:
        """What was seen instead: objects of the wanted colour that fit no database entry (one
        lying on its side, a part the database lacks)."""
        p, objects = self.params, self.ctx.scene.objects
        colour = p["colour"] or (objects.objects[p["object"]].colour
                                 if p["object"] in objects.objects else "")
        seen = [d for d in detections if d.name == "unknown" and colour in ("", d.colour)]
        if not seen:
            return ""
        what = f"{colour} object" if colour else "object"
        where = ", ".join("({:.2f}, {:.2f}, {:.2f})".format(*d.position) for d in seen)
        return f"; an unidentified {what} is at {where} (knocked over, or not in the database)"

    def cancel(self) -> None:
        if getattr(self, "arm", None) is not None:
            self.arm.halt("cancelled")


SKILLS = [Perceive]
