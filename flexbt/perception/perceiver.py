"""Perceiver: tags and colour blobs fused into posed, identified objects.

Each colour blob is lifted to 3-D with the depth image; its top face gives the centre and, for
boxes, the yaw; its shape (round or rectangular, footprint, height) is matched against the object
database entries of its colour. A tag decoded inside a blob names the object outright and gives its
yaw. A round object lying on its side is matched as such: its top is a band as long as the
object is tall, and it stands as high as it is wide (its axis gives the yaw); with a cup's handle
up, the band below the handle. A blob that fits no entry is reported as unknown rather than
forced onto one.
"""

from __future__ import annotations

import time

import cv2
import numpy as np
import pinocchio as pin

from flexbt.errors import ConfigError
from flexbt.perception.colour import Blob, ColourSegmenter
from flexbt.perception.detection import Detection
from flexbt.perception.tags import TagDetector, TagObservation
from flexbt.scene.objects import ObjectDatabase, ObjectSpec
from flexbt.sim.state import CameraImage

TOP_BAND = 0.006        # m: points this close to the highest one form the top face
MAX_EXTENT = 0.16       # m: larger blobs are fixtures (bins, the robot), not objects
MIN_SIZE = 0.012        # m: smaller blobs are slivers of a partly hidden object
SPLIT_ABOVE = 0.01      # m: in a blob split by tags, points this far above a tag are another's
EXPLAINED = 0.008       # m past an object's footprint its blob's points are still its own
BESIDE_SHARE = 0.25     # of a blob's points outside the object found in it: another beside it
SIDE_BAND = 0.03        # m: an object lying down shows its side this far below its top
LYING_TOL = 0.015       # m: a lying round object's length and height within this of its own
ROUND, RECT = np.pi / 4, 1.0
TAG_YAW_OFFSET = 0.0  # the marker's first edge runs along the object's x axis (builder layout)


class Perceiver:
    """Tags and colour blobs fused into posed, identified objects."""
    def __init__(self, objects: ObjectDatabase) -> None:
        self.objects = objects
        self.segmenter = ColourSegmenter(objects.colours)
        self.tags = TagDetector()
        self._tagged_colours = {o.colour for o in objects.objects.values() if o.tag is not None}
        self.last_timing_ms = 0.0

    def detect(self, image: CameraImage, camera_pose: pin.SE3) -> list[Detection]:
        if image.depth is None:
            raise ConfigError(f"camera '{image.camera}' gave no depth image: perception needs "
                              f"an RGB-D camera (depth: true in the robot's cameras:)")
        t0 = time.perf_counter()
        rot, pos = camera_pose.rotation, camera_pose.translation
        blobs = self.segmenter.segment(image.rgb, image.depth, image.intrinsics, rot, pos)
        gray = cv2.cvtColor(image.rgb, cv2.COLOR_RGB2GRAY)
        tags = self.tags.detect(gray)
        for blob in blobs:  # a tagged object's colour and no tag read on it: look closer
            if blob.colour in self._tagged_colours and self._tag_in(blob, tags) is None:
                known = {t.tag for t in tags}
                tags += [t for t in self.tags.detect_in(gray, blob.bbox) if t.tag not in known]
        blobs = [part for blob in blobs for part in self._split(blob, tags, image, rot, pos)]
        detections = []
        for blob in blobs:
            det = self._fuse(blob, tags, image, rot, pos)
            if det is not None:
                detections.append(det)
                other = self._beside(blob, det, tags, image, rot, pos)
                if other is not None:
                    detections.append(other)
        self.last_timing_ms = (time.perf_counter() - t0) * 1000
        return detections

    def _split(self, blob: Blob, tags: list[TagObservation], image: CameraImage,
               cam_rot: np.ndarray, cam_pos: np.ndarray) -> list[Blob]:
        """A blob with the tags of two or more objects of its colour is that many objects
        touching (a red box set down against the red cup came out as the cup alone): each
        point goes to the object whose side it is nearest across the floor (a tag sits at the
        middle of its object's top: the distance to it less the object's half width), one blob
        per tag, without the points above its tag (a taller neighbour's side)."""
        centres, owners, halves, tops = [], [], [], []
        for t, entry in self._tags_on(blob, tags):
            if t.tag in owners:
                continue
            corners = _lift(t.corners, image, cam_rot, cam_pos)
            if corners is not None:
                centres.append(corners.mean(axis=0)[:2])
                tops.append(float(corners[:, 2].mean()))
                halves.append(min(entry.size[0], entry.size[1]) / 2)
                owners.append(t.tag)
        if len(centres) < 2 or blob.pixels is None:
            return [blob]
        nearest = np.argmin(np.linalg.norm(
            blob.points[:, None, :2] - np.array(centres)[None], axis=2) - np.array(halves),
            axis=1)
        parts = [_part(blob, (nearest == k) & (blob.points[:, 2] < tops[k] + SPLIT_ABOVE))
                 for k in range(len(centres))]
        return [p for p in parts if len(p.points) >= 10] or [blob]

    def _beside(self, blob: Blob, det: Detection, tags: list[TagObservation],
                image: CameraImage, cam_rot: np.ndarray, cam_pos: np.ndarray
                ) -> Detection | None:
        """Another object of the blob's colour beside the one found in it, untagged (a red box
        in front of the red cup, one blob in the image, no tag read): the points outside the
        found object's footprint, where they are a good part of the blob, perceived again; a
        known object other than the first, or None (a cup's handle is a small part)."""
        entry = self.objects.get(det.name) if det.known else None
        if entry is None or det.lying or blob.pixels is None:
            return None
        off = blob.points[:, :2] - det.position[:2]
        if entry.shape == "box" and det.yaw is not None:
            c, s = np.cos(det.yaw), np.sin(det.yaw)
            local = np.abs(off @ np.array([[c, -s], [s, c]]))
            inside = (local[:, 0] < entry.size[0] / 2 + EXPLAINED) & \
                (local[:, 1] < entry.size[1] / 2 + EXPLAINED)
        else:
            inside = np.linalg.norm(off, axis=1) < entry.footprint_radius + EXPLAINED
        rest = ~inside
        if rest.sum() < max(40, BESIDE_SHARE * len(rest)):
            return None
        others = [t for t in tags if t.tag != det.tag]
        other = self._fuse(_part(blob, rest), others, image, cam_rot, cam_pos)
        return other if other is not None and other.known and other.name != det.name else None

    # --- one blob -----------------------------------------------------------------------------
    def _fuse(self, blob: Blob, tags: list[TagObservation], image: CameraImage,
              cam_rot: np.ndarray, cam_pos: np.ndarray) -> Detection | None:
        pts = blob.points
        centre = np.median(pts, axis=0)
        pts = pts[np.linalg.norm(pts[:, :2] - centre[:2], axis=1) < MAX_EXTENT]
        if len(pts) < 10:
            return None
        top_z = float(np.percentile(pts[:, 2], 99))
        top = pts[pts[:, 2] > top_z - TOP_BAND][:, :2]
        if len(top) < 5:
            return None
        height = top_z - float(np.percentile(pts[:, 2], 1))
        tag = self._tag_in(blob, tags)
        if height < MIN_SIZE and tag is None:
            # flat: a painted surface (the robot's own base), not an object; a tagged top seen
            # from straight above shows no side, and its tag says what it is
            return None
        hull = cv2.convexHull(top.astype(np.float32))
        (cx, cy), (w, h), angle = cv2.minAreaRect(hull)
        if min(w, h) < MIN_SIZE:  # no flat top: an object on its side (a cup's handle up)?
            return self._handle_up(blob, pts, tag, top_z, image) \
                or self._unidentified(blob, pts, top_z, height, image)
        if max(w, h) > MAX_EXTENT:
            return None
        fill = cv2.contourArea(hull) / max(w * h, 1e-9)
        entry, fit, lying = self._match(blob.colour, tag, (w, h), height, fill)
        if not lying and tag is not None and entry is not None and entry.rolls:
            # seen in part (the band runs off the image), its top's tag still says it lies: the
            # tag stands level-facing on its end
            on_end = self._tag_on_end(blob, tag, entry, image, cam_rot, cam_pos)
            if on_end is not None:
                return on_end
        if lying:  # its top is a band along its axis, the band's middle above the axis's
            entry = entry.on_its_side()
            tag = None  # a tag on its end face says what it is, not where its top is
        tag_xy = _lift(tag.corners, image, cam_rot, cam_pos) if tag is not None else None
        if tag_xy is not None and entry is not None:  # the tag sits at the top face's centre
            cx, cy = tag_xy.mean(axis=0)[:2]
        elif entry is not None and entry.shape != "box":
            cx, cy = _fit_circle(hull.reshape(-1, 2), entry.size[0] / 2)
        obj_height = entry.height if entry is not None else height
        position = np.array([cx, cy, top_z - obj_height / 2])
        yaw = self._yaw(entry, tag, image, cam_rot, cam_pos, (w, h), angle)
        rotation = self._tag_rotation(tag, entry, image, cam_rot, cam_pos) \
            if tag is not None else None
        confidence = 0.99 if (tag is not None and entry is not None) else fit
        if blob.touches_border:
            confidence *= 0.8
        return Detection(
            name=entry.name if entry else "unknown", cls=entry.cls if entry else "unknown",
            colour=blob.colour, position=position, yaw=yaw,
            size=np.array([max(w, h), min(w, h), height]), confidence=float(confidence),
            camera=image.camera, time=image.time, tag=None if tag is None else tag.tag,
            pixel=blob.bbox, rotation=rotation, lying=lying, partial=blob.touches_border)

    def _tag_on_end(self, blob: Blob, tag: TagObservation, entry: ObjectSpec,
                    image: CameraImage, cam_rot: np.ndarray,
                    cam_pos: np.ndarray) -> Detection | None:
        """The round object whose top's tag faces sideways (its normal within 30 degrees of
        level), lying: its centre half its height behind the tag along the normal, its axis
        along the normal. None where the tag faces up (it stands) or its pose is not read."""
        rotation = self._tag_rotation(tag, entry, image, cam_rot, cam_pos)
        corners = _lift(tag.corners, image, cam_rot, cam_pos)
        if rotation is None or corners is None or abs(rotation[2, 2]) > np.sin(np.radians(30)):
            return None
        normal = rotation[:, 2] * np.array([1.0, 1.0, 0.0])  # level: the tag's centre is on
        normal /= max(float(np.linalg.norm(normal)), 1e-9)   # the axis, the axis is level
        centre = corners.mean(axis=0) - normal * entry.height / 2
        return Detection(
            name=entry.name, cls=entry.cls, colour=entry.colour, position=centre,
            yaw=_wrap(float(np.arctan2(normal[1], normal[0]))),
            size=np.array(entry.on_its_side().size, float),
            confidence=0.9 * (0.8 if blob.touches_border else 1.0), camera=image.camera,
            time=image.time, tag=tag.tag, pixel=blob.bbox, lying=True,
            partial=blob.touches_border)

    def _handle_up(self, blob: Blob, pts: np.ndarray, tag: TagObservation | None,
                   top_z: float, image: CameraImage) -> Detection | None:
        """A cup lying with its handle up: the sliver on top is the handle, the band below it
        (``SIDE_BAND``) is as long as the cup is tall and no wider than it, and its body's top
        (the 90th percentile of its points: the handle's few are above) stands no higher than
        the cup is wide, and at least half that (a rim may hide its lower part). None where no
        cup of its colour fits."""
        upper = pts[pts[:, 2] > top_z - SIDE_BAND][:, :2]
        if len(upper) < 10:
            return None
        (cx, cy), (w, h), angle = cv2.minAreaRect(cv2.convexHull(upper.astype(np.float32)))
        body_top = float(np.percentile(pts[:, 2], 90))
        body = body_top - float(np.percentile(pts[:, 2], 1))
        named = self.objects.by_tag(tag.tag) if tag is not None else None
        cups = [named] if named is not None else list(self.objects.objects.values())
        fits = [(abs(max(w, h) - e.size[1]), e) for e in cups
                if e.shape == "cup" and e.colour == blob.colour
                and abs(max(w, h) - e.size[1]) <= LYING_TOL
                and min(w, h) <= e.size[0] + LYING_TOL
                and e.size[0] / 2 <= body <= e.size[0] + LYING_TOL]
        if not fits:
            return None
        miss, entry = min(fits, key=lambda f: f[0])
        yaw = np.radians(angle) + (0.0 if w >= h else np.pi / 2)  # along the band
        confidence = float(np.clip(0.9 - miss / 0.03, 0.6, 0.9))
        return Detection(
            name=entry.name, cls=entry.cls, colour=blob.colour,
            position=np.array([cx, cy, body_top - entry.size[0] / 2]), yaw=_wrap(yaw),
            size=np.array([max(w, h), min(w, h), body]),
            confidence=confidence * (0.8 if blob.touches_border else 1.0), camera=image.camera,
            time=image.time, tag=None, pixel=blob.bbox, lying=True,
            partial=blob.touches_border)

    @staticmethod
    def _unidentified(blob: Blob, pts: np.ndarray, top_z: float, height: float,
                      image: CameraImage) -> Detection | None:
        """A blob whose top is a sliver: an object lying down (no database object has a top
        like it) when its upper part is object-sized, else a sliver of a hidden one."""
        upper = pts[pts[:, 2] > top_z - SIDE_BAND][:, :2]
        if len(upper) < 10:
            return None
        (cx, cy), (w, h), _ = cv2.minAreaRect(cv2.convexHull(upper.astype(np.float32)))
        if min(w, h) < MIN_SIZE or max(w, h) > MAX_EXTENT:
            return None
        return Detection(name="unknown", cls="unknown", colour=blob.colour,
                         position=np.array([cx, cy, top_z - height / 2]), yaw=None,
                         size=np.array([max(w, h), min(w, h), height]), confidence=0.5,
                         camera=image.camera, time=image.time, tag=None, pixel=blob.bbox)

    @staticmethod
    def _tag_rotation(tag: TagObservation, entry: ObjectSpec | None, image: CameraImage,
                      cam_rot: np.ndarray, cam_pos: np.ndarray) -> np.ndarray | None:
        """The tag's full pose by solvePnP with its printed size, started from the pose its
        corners have in the depth image (small tags leave PnP alone ambiguous)."""
        if entry is None:
            return None
        corners = _lift(tag.corners, image, cam_rot, cam_pos, inset=1.0)
        if corners is None:
            return None
        half = entry.tag_size / 2
        square = np.array([[-half, half, 0], [half, half, 0], [half, -half, 0], [-half, -half, 0]])
        in_cam = (corners - cam_pos) @ cam_rot  # world -> camera frame
        rot0, t0 = _kabsch(square, in_cam)
        rvec, _ = cv2.Rodrigues(rot0)
        ok, rvec, _ = cv2.solvePnP(square.astype(np.float32), tag.corners.astype(np.float32),
                                   image.intrinsics.matrix, None, rvec, t0.reshape(3, 1).copy(),
                                   useExtrinsicGuess=True, flags=cv2.SOLVEPNP_ITERATIVE)
        rot = cv2.Rodrigues(rvec)[0] if ok else rot0
        if np.degrees(np.arccos(np.clip((np.trace(rot.T @ rot0) - 1) / 2, -1, 1))) > 15:
            rot = rot0  # PnP jumped to the mirror solution: keep the depth's
        # marker frame: x along its first edge, z out of the printed face (up, on a top face)
        return cam_rot @ rot @ _rz(-TAG_YAW_OFFSET)

    def _tag_in(self, blob: Blob, tags: list[TagObservation]) -> TagObservation | None:
        """The tag printed on this blob: inside its outline, and of an object of its colour
        (of several, the nearest its box's middle)."""
        x, y, w, h = blob.bbox
        centre = np.array([x + w / 2, y + h / 2])
        on = [t for t, _ in self._tags_on(blob, tags)]
        return min(on, key=lambda t: float(np.linalg.norm(t.center - centre)), default=None)

    def _tags_on(self, blob: Blob, tags: list[TagObservation]
                 ) -> list[tuple[TagObservation, ObjectSpec]]:
        """The tags inside the blob's box (2 px of slack) of objects of its colour."""
        x, y, w, h = blob.bbox
        out = []
        for tag in tags:
            entry = self.objects.by_tag(tag.tag)
            u, v = tag.center
            if entry is not None and entry.colour == blob.colour and \
                    x - 2 <= u <= x + w + 2 and y - 2 <= v <= y + h + 2:
                out.append((tag, entry))
        return out

    def _match(self, colour: str, tag: TagObservation | None, dims: tuple[float, float],
               height: float, fill: float) -> tuple[ObjectSpec | None, float, bool]:
        """The entry the top fits best, its confidence, and whether it lies on its side."""
        if tag is not None:
            entry = self.objects.by_tag(tag.tag)
            if entry is not None and entry.colour == colour:
                return entry, 0.99, _lying(entry, dims, height)
        meas_min, meas_max = sorted(dims)
        best, best_cost, best_lying = None, np.inf, False
        for entry in self.objects.objects.values():
            if entry.colour != colour:
                continue
            if _lying(entry, dims, height):
                side = entry.on_its_side()
                cost = (abs(meas_max - side.size[0]) + abs(height - side.height)) / 0.012
                if cost < best_cost:
                    best, best_cost, best_lying = entry, cost, True
                continue
            if entry.shape == "box":
                exp_min, exp_max = sorted(entry.size[:2])
                shape_fill = RECT
            else:
                exp_min = exp_max = entry.size[0]
                shape_fill = ROUND
            # a partly hidden top face is narrower, never wider, than the object's
            over = max(meas_min - exp_min, 0.0)
            dmax, dh = abs(meas_max - exp_max), abs(height - entry.height)
            if dmax > 0.015 or over > 0.015 or dh > 0.03:
                continue
            cost = dmax / 0.012 + over / 0.012 + dh / 0.02
            if meas_min > 0.8 * exp_min:  # seen whole: its outline tells round from square
                cost += abs(fill - shape_fill) / 0.1
            if cost < best_cost:
                best, best_cost, best_lying = entry, cost, False
        if best is None:
            return None, 0.5, False
        return best, float(np.clip(0.95 - 0.05 * best_cost, 0.6, 0.95)), best_lying

    def _yaw(self, entry: ObjectSpec | None, tag: TagObservation | None, image: CameraImage,
             cam_rot: np.ndarray, cam_pos: np.ndarray, dims: tuple[float, float],
             angle: float) -> float | None:
        if tag is not None:
            corners = _lift(tag.corners, image, cam_rot, cam_pos)
            if corners is not None:
                edge = (corners[1] - corners[0]) + (corners[2] - corners[3])
                return _wrap(float(np.arctan2(edge[1], edge[0])) + TAG_YAW_OFFSET)
        if entry is None or entry.shape != "box":
            return None
        w, h = dims
        yaw = np.radians(angle) + (0.0 if w >= h else np.pi / 2)  # along the long side
        if entry.size[0] < entry.size[1]:
            yaw += np.pi / 2
        return _wrap(yaw)


def _lying(entry: ObjectSpec, dims: tuple[float, float], height: float) -> bool:
    """Does a top of extents ``dims``, standing ``height`` high, fit the round ``entry`` lying
    on its side better than upright? (Its top is then a band along its axis, no wider than it
    is; it stands as high as it is wide.)"""
    if not entry.rolls:
        return False
    diameter, length = entry.size
    meas_min, meas_max = sorted(dims)
    return (abs(meas_max - length) <= LYING_TOL and abs(height - diameter) <= LYING_TOL
            and meas_min <= diameter + LYING_TOL
            and abs(height - length) > abs(height - diameter))


def _part(blob: Blob, keep: np.ndarray) -> Blob:
    """The blob of ``blob``'s points where ``keep``: its mask, box and border from them."""
    pu, pv = blob.pixels[keep, 0], blob.pixels[keep, 1]
    height, width = blob.mask.shape
    mask = np.zeros_like(blob.mask)
    mask[pv, pu] = True
    if len(pu) == 0:
        return Blob(blob.colour, mask, (0, 0, 0, 0), blob.points[keep], False, blob.pixels[keep])
    bx, by = int(pu.min()), int(pv.min())
    bw, bh = int(pu.max()) - bx + 1, int(pv.max()) - by + 1
    border = bx <= 1 or by <= 1 or bx + bw >= width - 1 or by + bh >= height - 1
    return Blob(blob.colour, mask, (bx, by, bw, bh), blob.points[keep], border,
                blob.pixels[keep])


def _lift(pixels: np.ndarray, image: CameraImage, cam_rot: np.ndarray, cam_pos: np.ndarray,
          inset: float = 0.8) -> np.ndarray | None:
    """World points of tag corners, read from depth a little inside the marker; ``inset=1``
    gives the corners themselves (depth read inside, the ray through the corner)."""
    centre = pixels.mean(axis=0)
    inner = centre + 0.8 * (pixels - centre)
    rays_at = centre + inset * (pixels - centre)
    k = image.intrinsics
    depths = []
    for u, v in inner:
        ui, vi = round(float(u)), round(float(v))
        if not (0 <= ui < k.width and 0 <= vi < k.height):
            return None
        depths.append(float(image.depth[vi, ui]))  # the plate is flat: inside holds at a corner
    return k.back_project(rays_at[:, 0], rays_at[:, 1], np.array(depths), cam_rot, cam_pos)


def _kabsch(model: np.ndarray, measured: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation taking ``model`` points onto ``measured`` ones."""
    mc, sc = model.mean(axis=0), measured.mean(axis=0)
    u, _, vt = np.linalg.svd((model - mc).T @ (measured - sc))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rot = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rot, sc - rot @ mc


def _fit_circle(points: np.ndarray, radius: float) -> tuple[float, float]:
    """Centre of a circle of known radius through the visible rim (the top face's hull)."""
    c = points.mean(axis=0)
    for _ in range(10):
        d = points - c
        dist = np.maximum(np.linalg.norm(d, axis=1), 1e-9)
        residual = dist - radius
        jac = -d / dist[:, None]
        step, *_ = np.linalg.lstsq(jac, -residual, rcond=None)
        c = c + step
        if np.linalg.norm(step) < 1e-5:
            break
    return float(c[0]), float(c[1])


def _rz(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _wrap(a: float) -> float:
    return float((a + np.pi) % (2 * np.pi) - np.pi)
