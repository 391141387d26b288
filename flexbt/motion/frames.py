"""Orientations that the motion layer and the skills share."""

from __future__ import annotations

import numpy as np

DOWN = np.diag([1.0, -1.0, -1.0])  # the tool axis pointing down (x along the world's x)
DOWN.setflags(write=False)         # one shared constant: nobody may change it in place
