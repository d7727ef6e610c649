"""Per-frame detection time for 1 and 6 objects, per matcher, at 640x480 (issue 3, item 7; issue 19, item 1).

Frames are synthetic composites of real photos from skimage.data: six textured faces 0.18 m wide
at 0.72 m in front of a brick-wall photo, rendered with their exact depth
(`hri.perception.synthetic`). Cases: ``1 in 1`` = one face in the frame, one template;
``1 in 6`` = the six-face frame searched for one template; ``6 in 6`` = the six-face frame, six
templates. ``6 in 6`` / ``1 in 6`` isolates the cost of more objects to look for (same frame);
``6 in 6`` / ``1 in 1`` also includes the busier frame's extra keypoints. Each configuration runs
``--repeats`` timed frames after a warm-up; the median of each stage is reported, with the process CPU time of the
whole call (all threads; less sensitive than wall-clock time to other jobs on a shared machine).
Wall-clock timings are inflated by whatever else the machine runs (the load average is printed).

Overhead ratios (issue 19): each timed frame is followed by OpenCV's own ``detectAndCompute`` on
the same grey frame (the extractor's OpenCV object; asift: its base's), so that both see the same
load; printed per case: features / OpenCV (the feature stage's overhead: input checks, grey
conversion, keypoint conversion) and total / features (matching, homography and pose). Then the
matcher's kNN search alone (`search_ms`: every index of `hri.perception.matching.FeatureMatcher`
queried with the frame's descriptors, as in matching, without the ratio test), printed as
search / features: the part of total / features that only a cheaper search can remove (issue 19).

    python -m hri.perception.benchmark [--descriptors sift,orb] [--repeats 15] [--pose paper]
        [--search coarse_to_fine] [--feature-params '{"nOctaveLayers": 2}'] [--json out.json]
        [--params '{}' --params '{"flann_checks": 16, "knn": 8}']

Side by side (issue 19): ``--params JSON`` (detector keyword parameters, matcher and homography,
`hri.perception.detector.ObjectDetector`) sets a configuration; given several times, the
configurations take turns on each case in rounds of `ROUND_FRAMES` frames (the order reversed
every other round, so that other load on the machine hits them alike), ``--repeats`` frames each,
and each row names its configuration; the figures are the medians over all of its frames.

``--search coarse_to_fine`` (or ``depth_roi``) times that search (`hri.perception.search`) instead of the whole frame;
its features / OpenCV ratio is then below 1 (OpenCV describes the whole frame).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import cv2
import numpy as np
from skimage import data

from hri.perception.detector import ObjectDetector
from hri.perception.synthetic import facing_pose, intrinsics, render_planes
from hri.perception.template import Template

PHOTOS = ("astronaut", "chelsea", "coffee", "camera", "immunohistochemistry", "coins")
POSITIONS = [(-0.21, -0.11), (0.0, -0.11), (0.21, -0.11), (-0.21, 0.1), (0.0, 0.1), (0.21, 0.1)]


def scenes():
    """(templates, render) for 1 and for 6 objects, and K."""
    templates = [Template(name, getattr(data, name)(), 0.18) for name in PHOTOS]
    K = intrinsics(640, 480, 62.0)
    wall = cv2.resize(cv2.GaussianBlur(data.brick(), (0, 0), 1.0), (640, 480))
    background = np.dstack([wall] * 3)
    items = [
        (t, facing_pose(x, y, 0.72, (10 * (i % 3) - 10, 15 - 10 * (i % 2), 5 * i)))
        for i, (t, (x, y)) in enumerate(zip(templates, POSITIONS))
    ]
    one = render_planes([(templates[0], facing_pose(0.0, 0.0, 0.72, (-10, 15, 0)))], K, background=background, background_depth_m=1.2)
    six = render_planes(items, K, background=background, background_depth_m=1.2)
    return {"1 in 1": (templates[:1], one), "1 in 6": (templates[:1], six), "6 in 6": (templates, six)}, K


def opencv_of(detector: ObjectDetector):
    """The OpenCV Feature2D behind the detector's extractor (asift: its base's), or None."""
    extractor = detector.features.extractor
    return getattr(extractor, "opencv", None) or getattr(getattr(extractor, "base", None), "opencv", None)


def searches(matcher, descriptors: np.ndarray):
    """A function running every kNN query `FeatureMatcher.match` makes for a frame's descriptors
    (its indexes' and, with simulated views, its identity matcher's), without the ratio test."""
    parts = []
    while matcher is not None:
        parts += [(index, matcher.k_) for index in matcher.indexes_]
        matcher = matcher.identity_
    return lambda: [index.query(descriptors, k) for index, k in parts]


ROUND_FRAMES = 5  # frames per configuration per turn with several --params


def measure(detector: ObjectDetector, render, K, repeats: int, warmup: int = 2) -> dict:
    """Median wall-clock milliseconds per stage, and of the process CPU time (all threads), over
    ``repeats`` frames after ``warmup`` warm-up frames; each frame followed by OpenCV's own
    ``detectAndCompute`` on the same grey frame (``opencv_ms``) and by the matcher's kNN search
    alone (``search_ms``, `searches`), and the per-frame ratios' medians (`summarise`)."""
    return summarise(frames(detector, render, K, repeats, warmup))


def frames(detector: ObjectDetector, render, K, repeats: int, warmup: int = 2) -> list[dict]:
    """Per timed frame (after ``warmup`` untimed ones): the detector's result, its process CPU
    milliseconds and those of OpenCV's own ``detectAndCompute`` and of the kNN search alone
    (None when the detector has no OpenCV extractor or does not search the full frame)."""
    gray = cv2.cvtColor(render.rgb, cv2.COLOR_RGB2GRAY)
    opencv = opencv_of(detector)
    search = None if detector.search != "full" else searches(detector.matcher, detector.features.describe(gray).descriptors)
    for _ in range(warmup):
        detector.run(render.rgb, render.depth, K)
    out = []
    for _ in range(repeats):
        c0 = time.process_time()
        frame = {"result": detector.run(render.rgb, render.depth, K), "cpu": 1000 * (time.process_time() - c0),
                 "opencv": None, "search": None}
        if opencv is not None:
            t0 = time.perf_counter()
            opencv.detectAndCompute(gray, None)
            frame["opencv"] = 1000 * (time.perf_counter() - t0)
        if search is not None:
            t0 = time.perf_counter()
            search()
            frame["search"] = 1000 * (time.perf_counter() - t0)
        out.append(frame)
    return out


def side_by_side(detectors: list[ObjectDetector], render, K, repeats: int) -> list[dict]:
    """`measure` of each detector on one frame; several take turns in rounds of `ROUND_FRAMES`
    frames, the order reversed every other round (module docstring)."""
    if len(detectors) == 1:
        return [measure(detectors[0], render, K, repeats)]
    timed = [[] for _ in detectors]
    for d in detectors:
        frames(d, render, K, 0)  # the warm-up frames
    for r in range(-(-repeats // ROUND_FRAMES)):
        order = list(range(len(detectors)))[::1 if r % 2 == 0 else -1]
        for i in order:
            timed[i] += frames(detectors[i], render, K, min(ROUND_FRAMES, repeats - r * ROUND_FRAMES), warmup=0)
    return [summarise(t) for t in timed]


def summarise(timed: list[dict]) -> dict:
    """`measure`'s medians over `frames`' timed frames."""
    runs, cpu = [f["result"] for f in timed], [f["cpu"] for f in timed]
    raw = [f["opencv"] for f in timed if f["opencv"] is not None]
    knn = [f["search"] for f in timed if f["search"] is not None]
    stages = runs[0].timings_ms.keys()
    out = {f"{s}_ms": float(np.median([r.timings_ms[s] for r in runs])) for s in stages}
    out["frames"] = len(runs)
    out["cpu_ms"] = float(np.median(cpu))
    out["detected"] = len(runs[-1].detections)
    out["total_over_features"] = float(np.median([r.timings_ms["total"] / r.timings_ms["features"] for r in runs]))
    if raw:
        out["opencv_ms"] = float(np.median(raw))
        out["features_over_opencv"] = float(np.median([r.timings_ms["features"] / t for r, t in zip(runs, raw)]))
    if knn:
        out["search_ms"] = float(np.median(knn))
        out["search_over_features"] = float(np.median([t / r.timings_ms["features"] for r, t in zip(runs, knn)]))
    return out


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--descriptors", default="sift", help="comma-separated descriptor names (default sift)")
    parser.add_argument("--matchers", default="per_template,shared")
    parser.add_argument("--pose", default="paper")
    parser.add_argument("--search", default="full", help="full (default), coarse_to_fine or depth_roi (hri.perception.search)")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--threads", type=int, default=None, help="cv2.setNumThreads (default: OpenCV's choice)")
    parser.add_argument("--feature-params", default="{}", help='JSON of descriptor parameters, e.g. \'{"nOctaveLayers": 2}\'')
    parser.add_argument("--params", action="append", default=None,
                        help='JSON of detector parameters, e.g. \'{"flann_checks": 16}\'; repeat it to time configurations side by side')
    parser.add_argument("--json", default=None, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    feature_params = json.loads(args.feature_params)
    try:
        configs = [json.loads(p) for p in args.params or ["{}"]]
    except ValueError as err:
        parser.error(f"--params: not JSON ({err})")
    if not all(isinstance(c, dict) for c in configs):
        parser.error("--params must be JSON objects, e.g. '{\"flann_checks\": 16}'")
    label = (lambda matcher, c: f"{matcher:13}") if len(configs) == 1 else (lambda matcher, c: f"{matcher} {json.dumps(c)}")
    if args.threads is not None:
        cv2.setNumThreads(args.threads)
    cases, K = scenes()
    print(f"# 640x480, OpenCV {cv2.__version__}, {cv2.getNumThreads()} threads, {os.cpu_count()} cores, "
          f"load average {os.getloadavg()[0]:.1f}, {platform.processor() or platform.machine()}")
    print(f"{'descriptor':10} {'matcher':13} {'case':>7} {'found':>5} {'total ms':>9} {'cpu ms':>7} {'features':>9} "
          f"{'matching':>9} {'homog.':>7} {'pose':>6} {'opencv':>7} {'feat/ocv':>8} {'total/feat':>10} {'search/feat':>11}")
    results = []
    for descriptor in args.descriptors.split(","):
        for matcher in args.matchers.split(","):
            rows = [{"descriptor": descriptor, "matcher": matcher, "search": args.search, "params": c} for c in configs]
            for n, (templates, render) in cases.items():
                detectors = [ObjectDetector(templates, descriptor, matcher, args.pose, feature_params=feature_params,
                                            search=args.search, **c) for c in configs]
                for row, m in zip(rows, side_by_side(detectors, render, K, args.repeats)):
                    row[n] = m
                    print(f"{descriptor:10} {label(matcher, row['params'])} {n:>7} {m['detected']:5d} {m['total_ms']:9.1f} {m['cpu_ms']:7.1f} {m['features_ms']:9.1f} "
                          f"{m['matching_ms']:9.1f} {m['homography_ms']:7.1f} {m['pose_ms']:6.1f} {m.get('opencv_ms', np.nan):7.1f} "
                          f"{m.get('features_over_opencv', np.nan):7.2f}x {m['total_over_features']:9.2f}x "
                          f"{m.get('search_over_features', np.nan):10.2f}x")
            for row in rows:
                for key in ("total_ms", "cpu_ms"):
                    row[f"ratio_same_frame_{key}"] = row["6 in 6"][key] / row["1 in 6"][key]
                    row[f"ratio_vs_single_{key}"] = row["6 in 6"][key] / row["1 in 1"][key]
                print(f"{'':10} {label(matcher, row['params'])} 6 in 6 / 1 in 6: {row['ratio_same_frame_total_ms']:.2f}x wall, "
                      f"{row['ratio_same_frame_cpu_ms']:.2f}x cpu; 6 in 6 / 1 in 1: {row['ratio_vs_single_total_ms']:.2f}x wall, "
                      f"{row['ratio_vs_single_cpu_ms']:.2f}x cpu")
            results += rows
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)


if __name__ == "__main__":
    main()
