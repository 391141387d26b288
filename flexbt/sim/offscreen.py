"""OffscreenRenderer: camera images from one model, in a GL context shared by the process.

``mujoco.Renderer`` makes a GL context per renderer, and under a software rasteriser (llvmpipe,
what headless CI has) a fresh context costs about 0.2 s before its first frame: once per world,
per mission, per campaign trial. Here each thread keeps one context and a renderer only makes
MuJoCo's render context for its model (about 0.02 s), with an offscreen buffer of its own size.
The images are the same as ``mujoco.Renderer``'s (a test compares them).
"""

from __future__ import annotations

import os
import threading

import mujoco
import numpy as np

from flexbt.errors import FlexbtError

_local = threading.local()
_gl_pid: list[int] = []   # the processes (this one, or the one it was forked from) that used GL


def gl_used() -> bool:
    """Has this process, or one it was forked from, made a GL context? Its driver's threads
    do not survive a fork: a child forked after that hangs in its first GL call."""
    return bool(_gl_pid)


def _shared_context(width: int, height: int) -> object | None:
    """This thread's GL context (None where MuJoCo has no headless GL: a viewer's own)."""
    from mujoco import gl_context

    if getattr(gl_context, "GLContext", None) is None:
        return None
    # a process forked from one that rendered inherits its context object, which is not valid
    # here: keyed by process
    pid, ctx = getattr(_local, "context", (None, None))
    if ctx is None or pid != os.getpid():
        backend = os.environ.get("MUJOCO_GL", "glfw")
        if backend == "glfw" and not os.environ.get("DISPLAY"):
            raise FlexbtError("no display for MuJoCo's GLFW rendering: headless rendering needs "
                              "MUJOCO_GL=egl (or osmesa) before mujoco is imported; import "
                              "flexbt first, or export MUJOCO_GL=egl")
        _gl_pid.append(os.getpid())
        ctx = gl_context.GLContext(width, height)
        _local.context = os.getpid(), ctx
    ctx.make_current()
    return ctx


# a preview's rounded shapes: fewer facets (numslices, numstacks, numquads; MuJoCo's defaults
# are 28, 16, 4), a fifth less per frame; the pictures differ by 0.3 levels of 255 on average
_PREVIEW_QUALITY = {"numslices": 16, "numstacks": 8, "numquads": 1}


class OffscreenRenderer:
    """Headless RGB and depth rendering of one image size."""
    def __init__(self, model: mujoco.MjModel, width: int, height: int,
                 max_geom: int = 10000, preview: bool = False,
                 option: mujoco.MjvOption | None = None, skybox: bool = True) -> None:
        """``preview``: for people, not perception: no shadows, reflections or multisampling,
        coarser round shapes (a fifth of the cost under a software rasteriser). ``option``:
        what is drawn (MuJoCo's default: geom groups 0-2); ``skybox``: the background."""
        if width <= 0 or height <= 0:
            raise FlexbtError(f"image size must be positive, got {width}x{height}")
        self.model, self.width, self.height, self.preview = model, width, height, preview
        self._context = _shared_context(width, height)
        vis, quality = model.vis.global_, model.vis.quality
        settings = {"offsamples": 0, **_PREVIEW_QUALITY} if preview else {}
        saved_size = vis.offwidth, vis.offheight
        saved_quality = {k: getattr(quality, k) for k in settings}
        vis.offwidth, vis.offheight = width, height  # the buffer this renderer needs, no larger
        for key, value in settings.items():
            setattr(quality, key, value)
        try:
            self._mjr = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        finally:
            vis.offwidth, vis.offheight = saved_size
            for key, value in saved_quality.items():
                setattr(quality, key, value)
        self._scene = mujoco.MjvScene(model, maxgeom=max_geom)
        if preview:
            self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
            self._scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = skybox
        self._option = option or mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._mjr.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR

    def _draw(self, data: mujoco.MjData, camera: int) -> None:
        if self._mjr is None:
            raise FlexbtError("render after close")
        if self._context is not None:
            self._context.make_current()  # type: ignore[attr-defined]
        cam = mujoco.MjvCamera()
        cam.type, cam.fixedcamid = mujoco.mjtCamera.mjCAMERA_FIXED, camera
        mujoco.mjv_updateScene(self.model, data, self._option, None, cam,
                               mujoco.mjtCatBit.mjCAT_ALL.value, self._scene)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr)
        mujoco.mjr_render(self._rect, self._scene, self._mjr)

    def buffers(self, data: mujoco.MjData, camera: int) -> tuple[np.ndarray, np.ndarray]:
        """A preview's colour and depth buffers as GL has them: bottom row first, depth from 1
        (near) to 0 (far), not metric."""
        if not self.preview:  # multisampling's resolve would shift the depth
            raise FlexbtError("raw buffers come from a preview renderer (no multisampling)")
        self._draw(data, camera)
        rgb = np.empty((self.height, self.width, 3), np.uint8)
        z = np.empty((self.height, self.width), np.float32)
        mujoco.mjr_readPixels(rgb, z, self._rect, self._mjr)
        return rgb, z

    def render(self, data: mujoco.MjData, camera: int, depth: bool = False
               ) -> tuple[np.ndarray, np.ndarray | None]:
        """RGB (H, W, 3) uint8 and, if asked, metric depth (H, W) float32 along the optical axis."""
        if depth and self.preview:
            rgb, z = self.buffers(data, camera)
            return np.flipud(rgb).copy(), self._metric(np.flipud(z))
        self._draw(data, camera)
        rgb = np.empty((self.height, self.width, 3), np.uint8)
        mujoco.mjr_readPixels(rgb, None, self._rect, self._mjr)
        if not depth:
            return np.flipud(rgb).copy(), None
        # depth from a pass without multisampling's resolve (as mujoco.Renderer does): the
        # resolved depth buffer is off by a fraction of a pixel
        flags = self._scene.flags
        saved = flags.copy()
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        try:
            mujoco.mjr_render(self._rect, self._scene, self._mjr)
        finally:
            np.copyto(flags, saved)
        z = np.empty((self.height, self.width), np.float32)
        mujoco.mjr_readPixels(None, z, self._rect, self._mjr)
        return np.flipud(rgb).copy(), self._metric(np.flipud(z))

    def _metric(self, z: np.ndarray) -> np.ndarray:
        """Depth-buffer values to metres (MuJoCo's zero-far depth map)."""
        extent = self.model.stat.extent
        near = np.float32(self.model.vis.map.znear * extent)
        far = np.float32(self.model.vis.map.zfar * extent)
        if self._scene.camera[0].orthographic:
            return (far - z.astype(np.float64) * (far - near)).astype(np.float32)
        c = np.float32(-0.5) * (-(far + near) / (far - near)) - np.float32(0.5)
        d = np.float32(-0.5) * (-(np.float32(2) * far * near) / (far - near))
        return (d / (z.astype(np.float64) + c)).astype(np.float32)

    def close(self) -> None:
        if self._mjr is not None:
            if self._context is not None:
                self._context.make_current()  # type: ignore[attr-defined]
            self._mjr.free()
            self._mjr = None
