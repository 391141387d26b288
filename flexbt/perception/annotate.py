"""Draw detections on an image: boxes, labels and the object's axes."""

from __future__ import annotations

import cv2
import numpy as np
import pinocchio as pin

from flexbt.perception.detection import Detection
from flexbt.sim.state import Intrinsics


def annotate(rgb: np.ndarray, detections: list[Detection], camera_pose: pin.SE3,
             intrinsics: Intrinsics) -> np.ndarray:
    """A BGR image (for cv2.imwrite) with every detection drawn."""
    out = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
    world_to_cam = camera_pose.inverse()
    rvec, _ = cv2.Rodrigues(world_to_cam.rotation)
    tvec = world_to_cam.translation
    for d in detections:
        x, y, w, h = d.pixel
        colour = (40, 200, 40) if d.known else (40, 40, 220)
        cv2.rectangle(out, (x, y), (x + w, y + h), colour, 1)
        label = f"{d.name} {d.confidence:.2f}" + (f" tag {d.tag}" if d.tag is not None else "")
        cv2.putText(out, label, (x, max(10, y - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1,
                    cv2.LINE_AA)
        yaw = d.yaw or 0.0
        axes = np.array([[0, 0, 0], [np.cos(yaw), np.sin(yaw), 0], [-np.sin(yaw), np.cos(yaw), 0],
                         [0, 0, 1]]) * 0.04 + d.position
        pts, _ = cv2.projectPoints(axes, rvec, tvec, intrinsics.matrix, None)
        pts = pts.reshape(-1, 2).astype(int)
        for k, c in ((1, (0, 0, 255)), (2, (0, 255, 0)), (3, (255, 0, 0))):
            if k < 3 and d.yaw is None:
                continue
            cv2.line(out, tuple(pts[0]), tuple(pts[k]), c, 2, cv2.LINE_AA)
    return out
