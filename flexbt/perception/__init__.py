"""Perception: objects found in rendered RGB-D images, posed in the world frame.

Only camera images and the robot's own state reach this package; ground truth never does.
"""

from flexbt.perception.camera import CameraModel
from flexbt.perception.detection import Detection
from flexbt.perception.perceiver import Perceiver

__all__ = ["CameraModel", "Detection", "Perceiver"]
