"""Malformed input to every `hri` command ends in one `error: ...` line on stderr and exit code 2,
never a traceback. Runs the real console entry point (`evaluation.cli.main`) in-process on files
made here (a truncated PNG, an 8000x8000 image, a half-written summary.json, a foreign
results.sqlite, ...). The README's "Reliability" table lists the same cases."""

from __future__ import annotations

import sqlite3
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from evaluation.cli import main
from evaluation.store import ResultStore

REPO = Path(__file__).resolve().parents[1]
SCENE = REPO / "scenes" / "single_object.toml"
PAPER = REPO / "hri" / "fusion" / "scenarios" / "paper.toml"


@pytest.fixture(scope="module")
def d(tmp_path_factory) -> Path:
    """A folder of malformed inputs."""
    d = tmp_path_factory.mktemp("bad")
    rng = np.random.default_rng(0)
    cv2.imwrite(str(d / "ok.png"), rng.integers(0, 256, (120, 160, 3), dtype=np.uint8))
    png = (d / "ok.png").read_bytes()
    (d / "truncated.png").write_bytes(png[: len(png) // 2])
    (d / "empty.png").write_bytes(b"")
    (d / "text.png").write_text("not an image")
    cv2.imwrite(str(d / "huge.png"), np.zeros((8000, 8000, 3), np.uint8))
    cv2.imwrite(str(d / "tiny.png"), np.zeros((4, 4, 3), np.uint8))
    cv2.imwrite(str(d / "depth_small.png"), np.zeros((10, 10), np.uint16))
    np.save(d / "depth_object.npy", np.array([1, "a"], dtype=object), allow_pickle=True)
    (d / "K_2x2.json").write_text("[[1, 2], [3, 4]]")
    (d / "K_nan.json").write_text("[[NaN, 0, 1], [0, 1, 1], [0, 0, 1]]")
    (d / "afile").write_text("a file where a folder is expected")
    for name, texture in (("texdir", None), ("textrunc", "truncated.png")):
        (d / name / "textures").mkdir(parents=True)
        if texture is None:
            (d / name / "textures" / "astronaut.png").mkdir()  # the texture is a folder
        else:
            (d / name / "textures" / "astronaut.png").write_bytes((d / texture).read_bytes())
        (d / name / "scene.toml").write_text(SCENE.read_text())
    (d / "bad_toml.toml").write_text("[camera\nprofile = 1\n")
    (d / "latin1.toml").write_bytes("# caf\xe9\n".encode("latin-1"))
    (d / "folder.toml").mkdir()
    (d / "half" / "summary.json").parent.mkdir()
    (d / "half" / "summary.json").write_text('{"run": {"quick": tr')
    (d / "list" / "summary.json").parent.mkdir()
    (d / "list" / "summary.json").write_text("[1, 2, 3]")
    (d / "norun").mkdir()
    (d / "garbage").mkdir()
    (d / "garbage" / "results.sqlite").write_bytes(b"not a database " * 20)
    (d / "foreign").mkdir()
    with sqlite3.connect(d / "foreign" / "results.sqlite") as con:
        con.execute("CREATE TABLE measurements (x INTEGER)")
    with ResultStore(d / "other") as store:  # a results store of another run (suite verbal, seed 5)
        store.start_run({"suites": ["verbal"], "scenes": [], "descriptors": [], "seed": 5, "quick": True,
                         "extra": {}, "scene_sha256": []}, 5, True, 1, REPO)
    (d / "gates_value.toml").write_text("[[gate]]\nkey = 'a.b'\nop = '>='\nvalue = 'high'\n")
    (d / "gates_dup.toml").write_text("[[gate]]\nkey = 'a.b'\nop = '>='\nvalue = 1\n" * 2)
    (d / "binary.txt").write_bytes(b"\xff\xfe\x00binary")
    (d / "not.wav").write_text("RIFF but not a wave")
    (d / "scenario_bad.toml").write_text("[[scenario]]\nid = 'x'\n")
    return d


# (id, arguments with {d} for the folder above, text the one error line must contain)
CASES = [
    ("render-out-under-a-file", ["render", str(SCENE), "--out", "{d}/afile/out"], "Not a directory"),
    ("render-out-in-dev-null", ["render", str(SCENE), "--out", "/dev/null/out"], "cannot create the folder"),
    ("render-texture-is-a-folder", ["render", "{d}/texdir/scene.toml", "--out", "{d}/o1"], "texture file not found"),
    ("render-texture-truncated-png", ["render", "{d}/textrunc/scene.toml", "--out", "{d}/o2"], "truncated PNG"),
    ("render-malformed-toml", ["render", "{d}/bad_toml.toml", "--out", "{d}/o3"], "malformed TOML"),
    ("render-scene-not-utf8", ["render", "{d}/latin1.toml", "--out", "{d}/o4"], "not a UTF-8 text file"),
    ("render-scene-is-a-folder", ["render", "{d}/folder.toml", "--out", "{d}/o5"], "Is a directory"),
    ("render-zero-frames", ["render", str(SCENE), "--out", "{d}/o6", "--frames", "0"], "--frames"),
    ("detect-truncated-png", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/truncated.png"], "not a readable image"),
    ("detect-8000x8000-image", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/huge.png"], "too large"),
    ("detect-empty-file", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/empty.png"], "not a readable image"),
    ("detect-text-as-png", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/text.png"], "not a readable image"),
    ("detect-4x4-image", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/tiny.png"], "too small"),
    ("detect-rgb-is-a-folder", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}"], "no such file"),
    ("detect-truncated-template", ["detect", "--template", "a={d}/truncated.png:0.1", "--rgb", "{d}/ok.png"], "not a readable image"),
    ("detect-negative-width", ["detect", "--template", "a={d}/ok.png:-1", "--rgb", "{d}/ok.png"], "width must be > 0"),
    ("detect-depth-size-mismatch", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--depth", "{d}/depth_small.png"], "does not match"),
    ("detect-depth-pickled-npy", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--depth", "{d}/depth_object.npy"], "not a readable .npy"),
    ("detect-K-2x2", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--K", "{d}/K_2x2.json"], "3x3"),
    ("detect-K-NaN", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--K", "{d}/K_nan.json"], "finite"),
    ("detect-unknown-descriptor", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--descriptor", "nope"], "unknown feature extractor 'nope'"),
    ("detect-overlay-under-a-file", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--overlay", "{d}/afile/x.png"], "is a file"),
    ("detect-overlay-unknown-type", ["detect", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png", "--overlay", "{d}/x.xyz"], "cannot write this image type"),
    ("detect-duplicate-templates", ["detect", "--template", "a={d}/ok.png:0.1", "--template", "a={d}/ok.png:0.1", "--rgb", "{d}/ok.png"], "unique"),
    ("parse-binary-file", ["parse", "--file", "{d}/binary.txt"], "cannot read"),
    ("parse-file-is-a-folder", ["parse", "--file", "{d}"], "cannot read"),
    ("parse-audio-not-wav", ["parse", "--audio", "{d}/not.wav"], "cannot read WAV"),
    ("parse-png-as-checkpoint", ["parse", "--checkpoint", "{d}/ok.png", "pick it up"], "needs the file and its ok.json"),
    ("parse-nothing-given", ["parse"], "exactly one of"),
    ("point-truncated-png", ["point", "--rgb", "{d}/truncated.png"], "not a readable image"),
    ("point-object-3-numbers", ["point", "--rgb", "{d}/ok.png", "--object", "a=1,2,3"], "8 finite pixel numbers"),
    ("point-object-NaN", ["point", "--rgb", "{d}/ok.png", "--object", "a=nan,0,1,0,1,1,0,1"], "8 finite pixel numbers"),
    ("point-theta-500", ["point", "--rgb", "{d}/ok.png", "--theta-t", "500"], "theta_t_deg"),
    ("point-unknown-gesture-rule", ["point", "--rgb", "{d}/ok.png", "--gesture", "nope"], "--gesture 'nope'"),
    ("fuse-scenario-missing-keys", ["fuse", "--scenario", "{d}/scenario_bad.toml"], "missing key"),
    ("fuse-scenario-is-a-folder", ["fuse", "--scenario", "{d}"], "cannot read scenario file"),
    ("fuse-scene-texture-folder", ["fuse", "--scene", "{d}/texdir/scene.toml", "--command", "pick it up"], "texture file not found"),
    ("fuse-unknown-scenario-id", ["fuse", "--scenario", str(PAPER), "--id", "nope"], "no such scenario"),
    ("eval-out-under-a-file", ["eval", "--suite", "rotation", "--quick", "--out", "{d}/afile/run"], "is a file, not a folder"),
    ("eval-resume-garbage-sqlite", ["eval", "--resume", "{d}/garbage"], "not an hri results store"),
    ("eval-out-garbage-sqlite", ["eval", "--suite", "verbal", "--quick", "--out", "{d}/garbage"], "not an hri results store"),
    ("eval-unknown-executor", ["eval", "--suite", "verbal", "--quick", "--executor", "slurm", "--out", "{d}/ex1"], "unknown executor"),
    ("eval-address-without-ray", ["eval", "--suite", "verbal", "--quick", "--address", "auto", "--out", "{d}/ex2"], "only for --executor ray"),
    ("sweep-unknown-executor", ["sweep", "--vary", "yaw_deg=0:10:5", "--executor", "slurm", "--out", "{d}/ex3"], "unknown executor"),
    ("eval-out-foreign-sqlite", ["eval", "--suite", "verbal", "--quick", "--out", "{d}/foreign"], "not an hri results store"),
    ("eval-resume-other-runs-store", ["eval", "--suite", "rotation", "--resume", "{d}/other"], "differs from the resumed run"),
    ("eval-out-other-runs-store", ["eval", "--suite", "verbal", "--quick", "--out", "{d}/other"], "already holds a run"),
    ("eval-gates-value-not-number", ["eval", "--suite", "verbal", "--out", "{d}/e1", "--gates", "{d}/gates_value.toml"], "'value' must be a number"),
    ("eval-junit-under-a-file", ["eval", "--suite", "verbal", "--out", "{d}/e2", "--junit", "{d}/afile/j.xml"], "is a file"),
    ("eval-junit-is-a-folder", ["eval", "--suite", "verbal", "--out", "{d}/e3", "--junit", "{d}"], "is a folder"),
    ("eval-set-without-value", ["eval", "--suite", "rotation", "--out", "{d}/e4", "--set", "angles"], "KEY=VALUE"),
    ("eval-unknown-suite", ["eval", "--suite", "nope", "--out", "{d}/e5"], "unknown suite"),
    ("compare-half-written-summary", ["compare", "{d}/half", "{d}/list"], "half-written"),
    ("compare-summary-is-a-list", ["compare", "{d}/list", "{d}/list"], "not a run summary"),
    ("compare-no-summary", ["compare", "{d}/norun", "{d}/list"], "no summary.json"),
    ("gates-check-duplicate-gate", ["gates", "check", "{d}/gates_dup.toml", "{d}/half"], "duplicate gate"),
    ("gates-check-half-written", ["gates", "check", str(REPO / "gates.toml"), "{d}/half"], "half-written"),
    ("gates-check-summary-is-a-list", ["gates", "check", str(REPO / "gates.toml"), "{d}/list"], "not a run summary"),
    ("gates-check-png-as-gates", ["gates", "check", "{d}/ok.png", "{d}/list"], "cannot read gates file"),
    ("verbal-train-out-under-a-file", ["verbal", "train", "--out", "{d}/afile/p.pt"], "is a file"),
    ("verbal-compare-out-under-a-file", ["verbal", "compare", "--out", "{d}/afile/cmp"], "is a file"),
    ("verbal-train-unknown-cell", ["verbal", "train", "--cell", "transformer", "--out", "{d}/p.pt"], "cell must be one of"),
    ("uoi-data-unknown-option", ["uoi-data", "--frames", "3"], "No such option"),
    ("uoi-data-negative-count", ["uoi-data", "--facing-sequences", "-1"], "--facing-sequences -1"),
    ("sweep-unknown-factor", ["sweep", "--vary", "nope=1:2:1", "--out", "{d}/s1"], "unknown factor"),
    ("sweep-out-under-a-file", ["sweep", "--vary", "yaw_deg=0:10:5", "--out", "{d}/afile/s2"], "is a file, not a folder"),
    ("bop-eval-missing-dataset", ["bop-eval", "{d}/missing", "{d}/missing.csv"], "no scene folders"),
]


@pytest.mark.parametrize("args, expected", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_and_exit_2(d, args, expected, monkeypatch, capfd):
    monkeypatch.setattr(sys, "argv", ["hri", *(a.replace("{d}", str(d)) for a in args)])
    with pytest.raises(SystemExit) as exit_info:
        main()
    out, err = capfd.readouterr()
    lines = err.strip().splitlines()
    assert exit_info.value.code == 2, (out, err)
    assert len(lines) == 1 and lines[0].startswith("error:") and expected in lines[0], err


def test_cases_cover_every_command():
    assert {c[1][0] for c in CASES} == {"render", "detect", "parse", "point", "fuse", "eval", "compare", "gates",
                                        "verbal", "uoi-data", "sweep", "bop-eval"}
    assert len(CASES) >= 30 and len({c[0] for c in CASES}) == len(CASES)
