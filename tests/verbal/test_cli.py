"""`hri parse` through the real command line entry point."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
KEYS = {"action", "object", "color", "size", "position", "destination", "attributes"}


def hri(*args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "evaluation.cli", *args], capture_output=True, text=True, env=env, cwd=ROOT)


def test_parse_json_prints_the_slots():
    proc = hri("parse", "grab the large green box on your right", "--json")
    assert proc.returncode == 0, proc.stderr
    row = json.loads(proc.stdout)
    assert set(row) == KEYS
    assert row == {"action": "grab", "object": "box", "color": "green", "size": "large", "position": "right",
                   "destination": None, "attributes": ["green", "large"]}


def test_parse_file_prints_one_json_object_per_line_and_a_table_without_json(tmp_path):
    f = tmp_path / "cmds.txt"
    f.write_text("give me the plate\n\nput the jar on the table\nblorp zinglewort\n")
    proc = hri("parse", "--file", str(f), "--json")
    assert proc.returncode == 0, proc.stderr
    rows = [json.loads(line) for line in proc.stdout.splitlines()]
    assert len(rows) == 3 and all(set(r) == KEYS for r in rows)
    assert (rows[0]["action"], rows[0]["object"]) == ("give", "plate")
    assert rows[1]["destination"] == "table"
    table = hri("parse", "--file", str(f))
    assert table.returncode == 0 and table.stdout.splitlines()[0].split()[:3] == ["NO", "Object", "Action"]


def test_bad_input_exits_2_with_one_line():
    for args in (("parse",), ("parse", "go left", "--file", "x.txt"), ("parse", "--file", "/no/such/file.txt"),
                 ("parse", "--audio", "/no/such.wav")):
        proc = hri(*args)
        assert proc.returncode == 2, (args, proc.stderr)
        assert proc.stderr.strip().startswith("error:") and len(proc.stderr.strip().splitlines()) == 1
