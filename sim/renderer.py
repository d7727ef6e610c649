"""The World's renderer: `mujoco.Renderer` on a GL context reused within the process.

With Mesa's llvmpipe (the software rasteriser every run here uses) the first MuJoCo render context
made in a fresh EGL context costs about 0.25 s of CPU (the driver's per-context set-up and shader
compilation); in a context that has held one before, 0.02-0.05 s. A person suite compiles a world
per population group, so `Renderer` takes its GL context from this process's idle ones and hands
it back on `close`. MuJoCo sets every GL state it renders with, so the pixels do not depend on what
the context rendered before (tests/sim/test_renderer.py). The idle contexts belong to the process
and thread that used them: a forked child starts with none.
"""

from __future__ import annotations

import os
import threading

import mujoco
from mujoco.rendering.classic import gl_context


class _IdleContexts:
    """The process's idle GL contexts, per thread (`take` one, `give` it back): a context stays
    current in the thread that last used it, so only that thread takes it again."""

    def __init__(self) -> None:
        self._pid, self._idle = os.getpid(), {}

    def take(self, width: int, height: int):
        if self._pid != os.getpid():  # a forked child: the parent's contexts are not its own
            self._pid, self._idle = os.getpid(), {}
        idle = self._idle.get(threading.get_ident())
        return idle.pop() if idle else gl_context.GLContext(width, height)

    def give(self, context) -> None:
        if self._pid == os.getpid():
            self._idle.setdefault(threading.get_ident(), []).append(context)


_IDLE = _IdleContexts()


class Renderer(mujoco.Renderer):
    """`mujoco.Renderer` (its defaults: 10000 geoms, font scale 150, offscreen buffer, depth read
    zero-far) whose GL context is an idle one of this process when there is one; `close` frees
    the MuJoCo context and keeps the GL context for the next Renderer."""

    def __init__(self, model: mujoco.MjModel, height: int, width: int) -> None:
        self._pooled = gl_context.GLContext is not None  # False: no GL context class (not EGL), mujoco's own
        if not self._pooled:
            super().__init__(model, height, width)
            return
        self._gl_context = self._mjr_context = None
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise ValueError(f"Renderer: image {width}x{height} exceeds the model's offscreen buffer "
                             f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}")
        self._width, self._height, self._model = width, height, model
        self._scene = mujoco.MjvScene(model=model, maxgeom=10000)
        self._scene_option = mujoco.MjvOption()
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._gl_context = _IDLE.take(width, height)
        self._gl_context.make_current()
        self._mjr_context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._mjr_context)
        self._mjr_context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._depth_rendering = self._segmentation_rendering = False

    def close(self) -> None:
        context = getattr(self, "_gl_context", None)
        if not getattr(self, "_pooled", False) or context is None:
            return super().close()
        if self._mjr_context is not None:
            with context.as_current():
                self._mjr_context.free()
            self._mjr_context = None
        self._gl_context = None
        if _IDLE is not None:  # None while the interpreter shuts down
            _IDLE.give(context)
