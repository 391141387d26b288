"""ColourSegmenter: saturated blobs of the known colours, lifted to 3-D with the depth image."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from flexbt.sim.state import Intrinsics

_MIN_SATURATION = 130   # the table's tan and the grey floor stay out
_MIN_VALUE = 35
_HUE_WINDOW = 9         # OpenCV hue units (0..179)
_MIN_PIXELS = 40
_DEPTH_EDGE = 0.01      # m across a 3x3 neighbourhood: a silhouette, not a surface


@dataclass(frozen=True)
class Blob:
    """A region of one object colour in an image, with its points lifted to 3-D."""

    colour: str
    mask: np.ndarray          # H x W bool
    bbox: tuple[int, int, int, int]
    points: np.ndarray        # N x 3 world points of the (eroded) blob
    touches_border: bool
    pixels: np.ndarray | None = None  # N x 2 (u, v): the image pixel of each point


def hue_of(rgb: tuple[float, float, float]) -> int:
    pixel = np.uint8([[[int(255 * c) for c in rgb]]])
    return int(cv2.cvtColor(pixel, cv2.COLOR_RGB2HSV)[0, 0, 0])


class ColourSegmenter:
    """Blobs of the object database's colours in an RGB-D image."""
    def __init__(self, colours: dict[str, tuple[float, float, float]]) -> None:
        self.hues = {name: hue_of(rgb) for name, rgb in colours.items()}
        self._kernel = np.ones((3, 3), np.uint8)
        self._close = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (7, 7))

    def segment(self, rgb: np.ndarray, depth: np.ndarray, intrinsics: Intrinsics,
                cam_rot: np.ndarray, cam_pos: np.ndarray) -> list[Blob]:
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        hue = hsv[:, :, 0].astype(np.int16)
        vivid = (hsv[:, :, 1] >= _MIN_SATURATION) & (hsv[:, :, 2] >= _MIN_VALUE)
        h, w = hue.shape
        blobs = []
        for name, target in self.hues.items():
            dist = np.abs(hue - target)
            dist = np.minimum(dist, 180 - dist)  # red wraps around
            mask = (vivid & (dist <= _HUE_WINDOW)).astype(np.uint8)
            ox, oy, cw, ch = cv2.boundingRect(mask)  # label only where the colour is
            if cw == 0:
                continue
            crop = mask[oy:oy + ch, ox:ox + cw]  # no opening: it would erase thin tag frames
            count, crop_labels, stats, _ = cv2.connectedComponentsWithStats(crop, connectivity=8)
            labels = np.zeros((h, w), np.int32)
            labels[oy:oy + ch, ox:ox + cw] = crop_labels
            for k in range(1, count):
                x, y, bw, bh, area = stats[k]
                x, y = x + ox, y + oy
                if area < _MIN_PIXELS:
                    continue
                region = (labels[y:y + bh, x:x + bw] == k).astype(np.uint8)
                # the object's outline, holes (its tag) and all, without mixed-depth edge pixels
                closed = cv2.morphologyEx(region, cv2.MORPH_CLOSE, self._close)
                contours, _ = cv2.findContours(closed, cv2.RETR_EXTERNAL,
                                               cv2.CHAIN_APPROX_SIMPLE)
                filled = np.zeros_like(region)
                cv2.drawContours(filled, contours, -1, 1, thickness=cv2.FILLED)
                d = depth[y:y + bh, x:x + bw]
                edge = (cv2.dilate(d, self._kernel) - cv2.erode(d, self._kernel)) > _DEPTH_EDGE
                # holes count only where they are not another object's colour (a tag is grey)
                own = region.astype(bool) | (filled.astype(bool) & ~vivid[y:y + bh, x:x + bw])
                core = own & ~edge  # the depth edges are the silhouette: no erosion needed
                vs, us = np.nonzero(core)
                if len(us) < _MIN_PIXELS // 2:
                    continue
                us, vs = us + x, vs + y
                z = depth[vs, us]
                points = intrinsics.back_project(us, vs, z, cam_rot, cam_pos)
                full = np.zeros((h, w), bool)
                full[y:y + bh, x:x + bw] = region.astype(bool)
                border = x <= 1 or y <= 1 or x + bw >= w - 1 or y + bh >= h - 1
                blobs.append(Blob(name, full, (int(x), int(y), int(bw), int(bh)), points,
                                  border, np.stack([us, vs], axis=1)))
        return blobs
