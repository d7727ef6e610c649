"""MediaPipe's legacy solutions imported without matplotlib (`hri.landmarks.solutions`)."""

import subprocess
import sys

import pytest

pytest.importorskip("mediapipe")


def _run_python(code: str) -> None:
    """Run ``code`` in a fresh interpreter (nothing imported yet); it must print ok at the end."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stdout.strip().endswith("ok"), out.stderr[-2000:]


def test_building_both_landmarkers_does_not_import_matplotlib_and_pyplot_still_works():
    code = (
        "import sys\n"
        "from hri.landmarks.face import FaceMeshLandmarker\n"
        "from hri.landmarks.pose import PoseLandmarker\n"
        "FaceMeshLandmarker().close(); PoseLandmarker().close()\n"
        "assert 'matplotlib' not in sys.modules and 'matplotlib.pyplot' not in sys.modules, sorted(sys.modules)\n"
        "from mediapipe.python.solutions import drawing_utils\n"
        "assert callable(drawing_utils.plt.figure)  # the stand-in imports the real pyplot on use\n"
        "import matplotlib\n"
        "import matplotlib.pyplot as plt\n"
        "assert type(plt).__name__ == 'module' and matplotlib.pyplot is plt and drawing_utils.plt.figure is plt.figure\n"
        "print('ok')\n"
    )
    _run_python(code)


def test_matplotlib_imported_first_is_left_alone():
    code = (
        "import matplotlib.pyplot as plt\n"
        "from hri.landmarks.solutions import solution\n"
        "solution('face_mesh')\n"
        "from mediapipe.python.solutions import drawing_utils\n"
        "assert drawing_utils.plt is plt\n"
        "print('ok')\n"
    )
    _run_python(code)
