"""Suite `uoi`: users of interest (Section 4.3): Table 4, Figure 21, the Figure 23 scenarios.

Faces are rendered mannequins (`sim.builders.person`, posed by `sim.human` + `sim.face_motion`)
read by real MediaPipe face mesh.
The facing and speaking landmark datasets are rendered once by `hri uoi-data` (see `build`) over
the development population (`populations/development.toml`: each sequence a group's looks and
light) and stored under `hri/uoi/data/`; the shipped facing model and the speaking thresholds are
chosen on them. The suite then compares the six classifiers of Table 4 on a 70/30 split, measures
speaking against sequence length and theta_s, and, over the run's population (default the test
population, `evaluation.group_figures`), re-renders fresh sequences to check the shipped facing
model and plays the three multi-party scenes of Figure 23 (users of interest, and speaking on both
people by the shipped lip motion, `hri.uoi.SHIPPED_SPEAKING`, and by the paper's rule), per group.

Modules: `scene` (the two mannequins, rendered face sequences), `data` (the stored datasets and
`hri uoi-data`), `cases`, `run`, `summary`, `report`.
"""

from __future__ import annotations

from evaluation.context import PackageSuite
from evaluation.suites.uoi import cases as _cases
from evaluation.suites.uoi import report, run, summary
from evaluation.suites.uoi.data import (FACING_DATA, FACING_MODEL, N_FACING_FRAMES, SPEAKING_DATA, build, calibrate,
                                        load_facing_dataset, load_speaking_dataset, uoi_data_command)
from evaluation.suites.uoi.scene import PEOPLE, Stage, cached_stage, face_scene, render_face_sequence, stage

__all__ = ["FACING_DATA", "FACING_MODEL", "N_FACING_FRAMES", "PEOPLE", "SPEAKING_DATA", "SUITE", "Stage", "build",
           "cached_stage", "calibrate", "face_scene", "load_facing_dataset", "load_speaking_dataset",
           "render_face_sequence", "stage", "uoi_data_command"]


SUITE = PackageSuite("uoi", _cases.cases, run.run_case, summary.summarize, report.report)
