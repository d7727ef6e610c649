"""One sweep case of the pointing module: the pointing suite's mannequin and webcam scene
(`evaluation.suites.pointing.build_world`; with a ``population_group`` factor, that group's person
under its lighting), the person placed by the person factors, making one
gesture, read by MediaPipe pose and classified (`hri.pointing.PointingClassifier`).

A frame gives two samples, one per hand (as the pointing suite: the pointing hand should be
classified pointing, the other not); recognised = both hands right. The seed index picks the
gesture (GESTURES[s mod 11]: the five arm presets with either hand, then not pointing), so every
design point sees the same gestures.
"""

from __future__ import annotations

import time

from evaluation.factors import camera, lighting

PRESETS = ("extended_outward", "extended_across", "bent_outward", "bent_across", "straight")
GESTURES = tuple((p, h) for p in PRESETS for h in ("left", "right")) + (("not_pointing", None),)


def _world(case: dict, ctx):
    """(World, Person) with the case's population group's person (the default mannequin without one)."""
    from evaluation.scenes_shared import population_world
    from evaluation.suites.pointing import build_world

    return population_world(ctx, "sweep-pointing", case, lambda appearance: build_world(False, appearance=appearance))


def place_person(person, c) -> None:
    """Stand ``person`` where the person factors of ``c`` say, facing the camera."""
    person.place(c.person_distance_m, c.person_bearing_deg, 0.0)


def run_pointing(case: dict, ctx) -> dict:
    from evaluation.suites.pointing import JITTER_DEG, find_body
    from evaluation.suites.sweep.run import conditions
    from hri.pointing import PointingClassifier

    c = conditions(case["values"])
    from evaluation.scenes_shared import case_lighting

    world, person = _world(case, ctx)
    place_person(person, c)
    preset, hand = case["gesture"]
    person.set_arm_preset(preset, hand or "right", jitter_deg=JITTER_DEG, seed=case["seed"])
    lighting.apply(world, c, any(n in lighting.NAMES for n in case["values"]), case_lighting(case))
    frame = world.render(seed=case["seed"], noise=True, depth_and_masks=False)  # the webcam: RGB and the ground truth
    rgb = camera.apply_image(frame.rgb, c)
    t0 = time.perf_counter()
    body, _ = find_body(rgb, ctx)  # the chosen body landmarker (evaluation.modules), MediaPipe by default
    result = PointingClassifier().classify(body) if body is not None else None
    time_ms = (time.perf_counter() - t0) * 1000.0
    truth = person.truth(frame)
    right = {h: bool(result and result.hands[h].pointing) == (truth.pointing_hand == h) for h in ("left", "right")}
    return {"case_id": case["case_id"], "point": case["point"], "seed_index": case["seed_index"],
            "descriptor": case["descriptor"], "gesture": preset, "hand": hand, **case["values"],
            "detected": body is not None, "recognised": all(right.values()),
            "accuracy": (right["left"] + right["right"]) / 2, "time_ms": time_ms}
