"""Suite `fusion`: the paper's Tables 6-8 as scenarios, and end-to-end fusion on rendered scenes.

Paper scenarios run through :class:`hri.fusion.Fuser` twice: with the scenario's given parsed
slots (what ``fusion.paper_scenarios_passed`` counts) and from the command text through the
chosen command parser (``--set parser=NAME``, default the shipped Bi-LSTM;
``fusion.paper_scenarios_parser_passed``).

End-to-end cases render the suite's own table scenes (built in code; ``--scene`` files are not
used), synthesise the command with espeak-ng (each case's rate, pitch and noise drawn from its seed,
`cases.speech_condition`; the recogniser's transcripts cached on disk keyed on the audio,
`speech.CachedRecognizer`, so a warm run's ``speech_ms`` is the cache's lookup) and score what `hri.Pipeline` (detector, body and
face landmarkers, pointing, gaze, speech recognizer, parser, fusion; the modules chosen with
``--set body_landmarker= face_landmarker= speech= parser=``, `evaluation.modules`) fuses against
the case's ground truth; the detector looks again at a contrast-normalised frame for the objects it
did not find (`hri.perception.search.SECOND_LOOK`), and the rows name the objects still missed (``missed``, with the
detector's reasons in ``missed_reasons``) and those found only by that second look
(``detected_second_look``). Each end-to-end scene's person looks like one group of the run's
population and stands in its light (`evaluation.group_figures`: spread by cue, the truly
ambiguous scenes a stratum of their own); `e2e_accuracy` and `ambiguity_detected_rate` are also
reported per group (`by_group`, `worst_group`, `worst_group_name`).

Modules: `scene` (objects, layouts, worlds, `detect_objects`), `cases`, `speech` (the spoken
commands), `run` (`hri.Pipeline` per scene), `summary`, `report`.
"""

from __future__ import annotations

from evaluation.context import PackageSuite
from evaluation.suites.fusion import cases as _cases
from evaluation.suites.fusion import report, run, summary
from evaluation.suites.fusion.run import e2e_pipeline, observe, outcome
from evaluation.suites.fusion.scene import (E2E_LAYOUT, E2E_OBJECTS, E2E_PERSON_M, E2E_SCALE, E2EObject, detect_objects,
                                            e2e_scene, e2e_world, object_textures)

__all__ = ["E2E_LAYOUT", "E2E_OBJECTS", "E2E_PERSON_M", "E2E_SCALE", "E2EObject", "SUITE", "detect_objects",
           "e2e_pipeline", "e2e_scene", "e2e_world", "object_textures", "observe", "outcome"]


SUITE = PackageSuite("fusion", _cases.cases, run.run_case, summary.summarize, report.report)
