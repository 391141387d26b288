"""TagDetector: AprilTag 36h11 markers in an image (OpenCV's aruco module)."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

MARGIN = 8  # pixels round a region searched again: a tag's quiet zone at its edge


@dataclass(frozen=True)
class TagObservation:
    """An AprilTag decoded in an image: its id and corners."""

    tag: int
    corners: np.ndarray  # 4 x 2 pixels, in the marker's own order

    @property
    def center(self) -> np.ndarray:
        return self.corners.mean(axis=0)


def _detector(refinement: int) -> cv2.aruco.ArucoDetector:
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = refinement
    return cv2.aruco.ArucoDetector(
        cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11), params)


def _observations(detector: cv2.aruco.ArucoDetector, gray: np.ndarray,
                  offset: tuple[int, int] = (0, 0)) -> list[TagObservation]:
    corners, ids, _ = detector.detectMarkers(gray)
    if ids is None:
        return []
    shift = np.array(offset, dtype=np.float32)
    return [TagObservation(int(i), c.reshape(4, 2) + shift)
            for i, c in zip(ids.ravel(), corners, strict=True)]


class TagDetector:
    """AprilTag 36h11 detection: OpenCV's contour-based candidates with sub-pixel corners over
    the whole image (small, distant tags: the head's), and, in a region where that found none,
    the AprilTag library's own quad search (a large tag seen close, whose narrow white margin
    at the edge of a top face the contour search loses: the wrist's at a pre-grasp pose). The
    second search costs three times the first over a whole image: it looks only where asked."""
    def __init__(self) -> None:
        self._contours = _detector(cv2.aruco.CORNER_REFINE_SUBPIX)
        self._quads = _detector(cv2.aruco.CORNER_REFINE_APRILTAG)

    def detect(self, gray: np.ndarray) -> list[TagObservation]:
        return _observations(self._contours, gray)

    def detect_in(self, gray: np.ndarray, bbox: tuple[int, int, int, int]
                  ) -> list[TagObservation]:
        """The quad search in ``bbox`` (x, y, width, height, pixels) and a margin round it."""
        x, y, w, h = bbox
        x0, y0 = max(x - MARGIN, 0), max(y - MARGIN, 0)
        crop = gray[y0:y + h + MARGIN, x0:x + w + MARGIN]
        return _observations(self._quads, np.ascontiguousarray(crop), (x0, y0))
