"""LayeredCamera: a fixed camera's pictures with what cannot move drawn once.

A software rasteriser pays for every pixel of every geom: the floor, the tables and the sky
behind them are most of a cell's frame and never change for a camera fixed in the world. Here
they are rendered once (colour and depth); each frame renders only the bodies that can move
(anything with a joint above it, and mocap bodies: people) and keeps, pixel by pixel, whichever
is nearer. With no shadows or reflections (a preview) a geom's shading does not depend on the
others, so the picture is the full render's, but for depth ties where a moving body touches a
fixed one (a test compares them).
"""

from __future__ import annotations

import copy

import cv2
import mujoco
import numpy as np

from flexbt.errors import FlexbtError
from flexbt.sim.offscreen import OffscreenRenderer

_HIDDEN, _FIXED, _MOVING = 3, 4, 5  # the geom and site groups of the layers' own model copy


def moving_bodies(model: mujoco.MjModel) -> np.ndarray:
    """Per body: can it move (a joint on its way to the world, or a mocap body there)?"""
    moving = np.zeros(model.nbody, bool)
    for b in range(1, model.nbody):  # parents come before their children
        moving[b] = (moving[model.body_parentid[b]] or model.body_jntnum[b] > 0
                     or model.body_mocapid[b] >= 0)
    return moving


def layers_apply(model: mujoco.MjModel, camera: int) -> bool:
    """Is ``camera`` fixed in the world, with every light fixed too?"""
    moving = moving_bodies(model)
    fixed = int(mujoco.mjtCamLight.mjCAMLIGHT_FIXED)
    return (not moving[model.cam_bodyid[camera]] and model.cam_mode[camera] == fixed
            and all(not moving[model.light_bodyid[k]] and model.light_mode[k] == fixed
                    for k in range(model.nlight)))


def _option(group: int, tendons: bool) -> mujoco.MjvOption:
    option = mujoco.MjvOption()
    option.geomgroup[:] = option.sitegroup[:] = 0
    option.geomgroup[group] = option.sitegroup[group] = 1
    if not tendons:
        option.tendongroup[:] = 0
    return option


class LayeredCamera:
    """Preview frames (no shadows, reflections or multisampling) of one fixed camera."""

    def __init__(self, model: mujoco.MjModel, camera: int, width: int, height: int) -> None:
        if not layers_apply(model, camera):
            raise FlexbtError(f"camera {camera} moves, or a light does: it has no fixed layer")
        self.camera = camera
        self._model = copy.copy(model)  # its groups are the layers'; the caller's stay
        shown = mujoco.MjvOption()
        moving = moving_bodies(model)
        for groups, bodies, visible in ((self._model.geom_group, model.geom_bodyid,
                                         shown.geomgroup),
                                        (self._model.site_group, model.site_bodyid,
                                         shown.sitegroup)):
            seen = np.array([0 <= g < len(visible) and visible[g] for g in groups], bool)
            groups[:] = np.where(seen, np.where(moving[bodies], _MOVING, _FIXED), _HIDDEN)
        fixed = OffscreenRenderer(self._model, width, height, preview=True,
                                  option=_option(_FIXED, tendons=False))
        posed = mujoco.MjData(self._model)  # the fixed bodies stand where any state has them
        mujoco.mj_fwdPosition(self._model, posed)
        self._back_rgb, self._back_depth = fixed.buffers(posed, camera)
        fixed.close()
        self._front = OffscreenRenderer(self._model, width, height, preview=True,
                                        option=_option(_MOVING, tendons=True), skybox=False)

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """RGB (H, W, 3) uint8 of ``data``'s state (posed: ``mj_fwdPosition`` done)."""
        rgb, depth = self._front.buffers(data, self.camera)
        nearer = cv2.compare(depth, self._back_depth, cv2.CMP_GT)  # 1 is near, 0 far
        out = self._back_rgb.copy()
        cv2.copyTo(rgb, nearer, out)  # OpenCV's: a tenth of numpy's masked copy
        return cv2.flip(out, 0)  # GL's rows run bottom up

    def close(self) -> None:
        self._front.close()
