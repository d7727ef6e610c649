"""Fusion of a verbal command with pointing, gaze and the objects in view into a task configuration.

The paper's contribution 6 (Sections 4.4 and 4.5): :class:`Fuser` turns a parsed command, the
pointed-at and gazed-at objects and the :class:`SceneObject` s in view into a
:class:`TaskConfiguration`, or :class:`Feedback` ("Need additional information to identify
object") when no unique object is identified.
"""

from hri.fusion.fuser import GAZE_CONFLICT, NAVIGATION_ACTIONS, Fuser
from hri.fusion.objects import SceneObject, objects_from_detections
from hri.fusion.position import POSITION_WORDS, resolve_position
from hri.fusion.queue import TaskQueue
from hri.fusion.task import NEED_ACTION, NEED_OBJECT, Feedback, TaskConfiguration

__all__ = [
    "GAZE_CONFLICT", "NAVIGATION_ACTIONS", "NEED_ACTION", "NEED_OBJECT", "POSITION_WORDS", "Feedback", "Fuser",
    "SceneObject", "TaskConfiguration", "TaskQueue", "objects_from_detections", "resolve_position",
]
