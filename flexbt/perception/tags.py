"""TagDetector: AprilTag 36h11 markers in an image (OpenCV's aruco module)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class TagObservation:
    """An AprilTag decoded in an image: its id and corners."""

    tag: int
    corners: np.ndarray  # 4 x 2 pixels, in the marker's own order

    @property
    def center(self) -> np.ndarray:
        return self.corners.mean(axis=0)


class TagDetector:
    """AprilTag 36h11 detection (OpenCV's aruco)."""
    def __init__(self) -> None:
        params = cv2.aruco.DetectorParameters()
        params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        self._detector = cv2.aruco.ArucoDetector(
            cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11), params)

    def detect(self, gray: np.ndarray) -> list[TagObservation]:
        corners, ids, _ = self._detector.detectMarkers(gray)
        if ids is None:
            return []
        return [TagObservation(int(i), c.reshape(4, 2)) for i, c in zip(ids.ravel(), corners,
                                                                         strict=True)]
