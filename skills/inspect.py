"""inspect: quality inspection of a part from a camera image: identity, size, surface marks."""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np

from flexbt.perception.detection import Detection
from flexbt.skill import Param, Skill, Status

SIZE_TOLERANCE = 0.006   # m on each measured extent
MARK_PIXELS = 12         # dark pixels on the sides that make a flaw
_SETTLE = 0.5
_EDGE_PX = 1           # silhouette pixels set aside: colour and depth blend there


class Inspect(Skill):
    """The ``inspect`` skill: inspect a perceived part: right part, right size, no marks on its
    sides; pass or fail."""

    NAME = "inspect"
    DOC = "inspect a perceived part: right part, right size, no marks on its sides; pass or fail"
    PARAMS = (Param("object", str, doc="the part's name", names="object"),
              Param("camera", str, "head", "the camera to inspect with", names="camera"),
              Param("tilt", float, 0.8, "head tilt (rad)"))
    TIME_LIMIT = 10.0

    def start(self) -> None:
        if self.ctx.robot.spec.head is not None and self.params["camera"] == "head":
            self.ctx.robot.set_head(0.0, self.params["tilt"])

    def step(self) -> Status:
        if self.elapsed() < _SETTLE:
            return Status.RUNNING
        if self.ctx.perception is None:
            return self.fail("this scene has no object database to inspect against")
        name = self.params["object"]
        look = self.ctx.perception.look(self.params["camera"])
        det = next((d for d in look.detections if d.name == name), None)
        if det is None:
            return self.fail(self.ctx.perception.missing(self.params["camera"], name))
        spec = self.ctx.scene.objects.get(name)
        expect = np.array(sorted(spec.size[:2] if spec.shape == "box" else [spec.size[0]] * 2))
        measured = np.array(sorted(det.size[:2]))
        if abs(det.size[2] - spec.height) > SIZE_TOLERANCE or measured[1] > expect[1] + \
                SIZE_TOLERANCE:
            return self.fail(f"{name} fails inspection: measured {det.size[2] * 1000:.0f} mm "
                             f"high, {measured[1] * 1000:.0f} mm wide (expected "
                             f"{spec.height * 1000:.0f} and {expect[1] * 1000:.0f} mm)")
        q = self.ctx.perception.model.state_configuration(self.ctx.robot.state())
        pose = self.ctx.perception.camera(self.params["camera"]).pose(q)
        marks = side_marks(look.image, pose, det, spec.height)
        if marks >= MARK_PIXELS:
            return self.fail(f"{name} fails inspection: {marks} dark pixels (marks) on its sides")
        self.feedback_message = f"{name} passes inspection"
        return Status.SUCCESS



def side_marks(image: Any, pose: Any, det: Detection, height: float) -> int:
    """Dark, unsaturated pixels inside the part's own silhouette on its sides (``image`` the
    camera's, ``pose`` where it was). The silhouette, where the depth image's points lie on
    the sides, is eroded first: an edge pixel blends the part's colour with what lies behind
    it, and a dark floor behind a ragged outline (a cup's handle) read as marks."""
    k = image.intrinsics
    x, y, w, h = det.pixel
    m = 3
    x0, y0 = max(0, x - m), max(0, y - m)
    x1, y1 = min(k.width, x + w + m), min(k.height, y + h + m)
    vs, us = np.mgrid[y0:y1, x0:x1]
    us, vs = us.ravel(), vs.ravel()
    pts = k.back_project(us, vs, image.depth[vs, us], pose.rotation, pose.translation)
    radius = max(det.size[0], det.size[1]) / 2 + 0.005
    near = np.linalg.norm(pts[:, :2] - det.position[:2], axis=1) < radius
    top = det.position[2] + height / 2
    side = (pts[:, 2] < top - 0.006) & (pts[:, 2] > det.position[2] - height / 2 + 0.004)
    sides = (near & side).reshape(y1 - y0, x1 - x0).astype(np.uint8)
    inside = cv2.erode(sides, np.ones((3, 3), np.uint8), iterations=_EDGE_PX) > 0
    hsv = cv2.cvtColor(image.rgb[y0:y1, x0:x1], cv2.COLOR_RGB2HSV)
    dark = (hsv[:, :, 2] < 70) & (hsv[:, :, 1] < 120)
    return int(np.count_nonzero(dark & inside))


SKILLS = [Inspect]
