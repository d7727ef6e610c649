"""The uoi suite's cases: Table 4's classifiers, the speaking sweeps (Figure 21), and over the
population the facing re-renders and the Figure 23 scenes (`SCENARIOS`), one case group per
population group (`evaluation.group_figures.population_cases`)."""

from __future__ import annotations

from evaluation.group_figures import population_cases
from evaluation.populations import per_group_option, suite_population
from evaluation.suite import SuiteOptions
from evaluation.suites.uoi.data import THETAS

SPEAKING_LENGTHS = (1, 2, 3, 5, 8, 10, 15, 20)  # Figure 21a
SCENARIOS = {
    # Figure 23: (left script, right script, expected users of interest)
    "a_both_face_robot_right_speaks": ({"look": "camera", "speaking": False}, {"look": "camera", "speaking": True}, ["right"]),
    "b_right_faces_robot_and_speaks": ({"look": "other", "speaking": True}, {"look": "camera", "speaking": True}, ["right"]),
    "c_face_each_other_both_speak": ({"look": "other", "speaking": True}, {"look": "other", "speaking": True}, []),
}
SCENARIO_FRAMES = 18  # (issue 14: was 24) the speaking vote's 15 frames filled, 4 decisions scored per person
SPEAKING_SCORED_FROM = 15  # speaking decisions in the scenes are scored from this frame on (the vote's n filled)
RERENDER_PER_GROUP = 1  # facing re-checks per population group in a spread run
SCENARIO_PLACES = {"left": (0.75, -14.0), "right": (1.05, 12.0)}  # face distance (m), bearing (deg)
# The scene whose two people both face the robot, one silent and one speaking: every one of its
# frames can be decided. In b the left person and in c both are turned 40-90 deg, where face mesh
# often loses the face or the facing model cannot place it (no speaking decision, `UserOfInterest`):
# on the development population (spread, seeds 1 and 2) the one group dealt only a c scene had no
# decided frame (glasses_low_bald_heavy, glasses_thin_slim_short), so a spread run gives every group
# one of these besides the scene it is dealt (`_scene_grid`).
SPEAKING_SCENARIO = "a_both_face_robot_right_speaks"
# The speaking rules every scene is played with (`hri.uoi.SPEAKING_RULES`) and the prefix of their
# row keys (`{person}_{prefix}speaking_right_frames`, ...): the paper's rule keeps the unprefixed keys.
RULE_PREFIX = {"paper": "", "lip_motion": "motion_"}


def _scene_grid(groups: int, full: bool, quick: bool) -> list[tuple[str, int]]:
    """(scenario, index among that scenario's scenes) of every Figure 23 scene before the deal.

    per_group=full: every group each scenario 3 times (once with `quick`). Spread: one
    SPEAKING_SCENARIO scene per group, then the other scenarios in turn, at least one per group
    (`spread_cases` deals the strata in this order, the turn carrying on, so every group gets one
    SPEAKING_SCENARIO scene and one of the others).
    """
    names = list(SCENARIOS)
    if full:
        picks = [names[j % len(names)] for j in range(len(names) * (1 if quick else 3))]
    else:
        others = [n for n in names if n != SPEAKING_SCENARIO]
        picks = [SPEAKING_SCENARIO] * groups + [others[j % len(others)] for j in range(max(groups, len(others)))]
    seen: dict[str, int] = {}
    out = []
    for name in picks:
        out.append((name, seen.get(name, 0)))
        seen[name] = seen.get(name, 0) + 1
    return out


def cases(options: SuiteOptions) -> list[dict]:
    """Table 4's classifiers, the speaking sweeps, then the re-renders and Figure 23 scenes over the population."""
    from hri.uoi import CLASSIFIERS

    cases = [{"case_id": f"facing:{c}", "kind": "facing", "classifier": c, "seed": options.seed} for c in CLASSIFIERS]
    cases.append({"case_id": "speaking:main", "kind": "speaking", "sweep": "main"})
    cases += [{"case_id": f"speaking:length:{n:02d}", "kind": "speaking", "sweep": "length", "n_frames": n}
              for n in SPEAKING_LENGTHS]
    cases += [{"case_id": f"speaking:theta:{t:.3f}", "kind": "speaking", "sweep": "theta", "theta_s": float(t)}
              for t in THETAS[:: 4 if options.quick else 1]]
    # rendered people over the population: per_group=full gives every group these grids; spread
    # deals out RERENDER_PER_GROUP re-checks per group and two scenes per group (`_scene_grid`)
    groups = len(suite_population(options).groups)
    full = per_group_option(options)
    n_rerender = (4 if options.quick else 40) if full else RERENDER_PER_GROUP * groups
    rerender = [{"case_id": f"rerender:{i:03d}", "kind": "rerender", "seed": 10_000 + 97 * options.seed + i}
                for i in range(n_rerender)]
    scenes = [{"case_id": f"scenario:{name}:{i}", "kind": "scenario", "scenario": name,
               "seed": 500 + 31 * options.seed + i} for name, i in _scene_grid(groups, full, options.quick)]
    # one case group per population group ("person/<group>"): a worker renders a group's people on one stage
    return (cases + population_cases(rerender, options, None, "person")
            + population_cases(scenes, options, lambda c: c["scenario"], "person"))
