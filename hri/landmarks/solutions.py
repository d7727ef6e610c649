"""Import one of MediaPipe's legacy solutions without paying for matplotlib.

`mediapipe.python.solutions` imports `drawing_utils`, which does ``import matplotlib.pyplot as
plt`` at its top for a 3-D plotting helper the framework never calls; matplotlib and pyplot are
over half of MediaPipe's import time (measured 2026-12-17 on the shared 2-core machine under load:
the face mesh and pose imports 3.7-4.2 s as they were, 1.2-1.5 s with the stand-ins).
`solution("face_mesh")` imports the solution with stand-ins (`_OnDemand`) in ``sys.modules`` for
``matplotlib`` and ``matplotlib.pyplot`` where they are not imported yet, and removes them again,
so `drawing_utils.plt` imports the real pyplot on the first name looked up in it and every later
``import matplotlib.pyplot`` is the ordinary one.
"""

from __future__ import annotations

import importlib
import sys
import types

_STAND_INS = ("matplotlib", "matplotlib.pyplot")


class _OnDemand(types.ModuleType):
    """Stands in for the module of the same name: the first name looked up in it imports the real
    module and is answered from it (an AttributeError while the stand-in is still registered)."""

    def __getattr__(self, attr: str):
        real = importlib.import_module(self.__name__)
        if real is self:
            raise AttributeError(f"{self.__name__}.{attr}: {self.__name__} is not imported yet")
        return getattr(real, attr)


def solution(name: str):
    """The module ``mediapipe.python.solutions.<name>`` (e.g. "face_mesh", "pose"); ImportError
    when MediaPipe is not installed."""
    stand_ins = {m: _OnDemand(m) for m in _STAND_INS if m not in sys.modules}
    if "matplotlib" in stand_ins and "matplotlib.pyplot" in stand_ins:
        stand_ins["matplotlib"].pyplot = stand_ins["matplotlib.pyplot"]
    sys.modules.update(stand_ins)
    try:
        # the package first: a blocked or missing package (sys.modules entry None) is an ImportError even
        # when the solution's own module was imported before
        package = importlib.import_module("mediapipe.python.solutions")
        return importlib.import_module(f"{package.__name__}.{name}")
    finally:
        for m, stand_in in stand_ins.items():
            if sys.modules.get(m) is stand_in:
                del sys.modules[m]
