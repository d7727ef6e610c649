"""`hri parse`: JSON output, files, bad input."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evaluation.cli import app
from hri.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
KEYS = {"action", "object", "color", "size", "position", "destination", "attributes"}


def hri(*args):
    result = CliRunner().invoke(app, list(args))
    if result.exception and not isinstance(result.exception, SystemExit):
        raise result.exception
    return result


def test_parse_json_prints_the_slots():
    result = hri("parse", "grab the large green box on your right", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout) == {"action": "grab", "object": "box", "color": "green", "size": "large",
                                         "position": "right", "destination": None, "attributes": ["green", "large"]}


def test_parse_file_prints_one_json_object_per_line_and_a_table_without_json(tmp_path):
    f = tmp_path / "cmds.txt"
    f.write_text("give me the plate\n\nput the jar on the table\nblorp zinglewort\n")
    rows = [json.loads(line) for line in hri("parse", "--file", str(f), "--json").stdout.splitlines()]
    assert len(rows) == 3 and all(set(r) == KEYS for r in rows)
    assert (rows[0]["action"], rows[0]["object"]) == ("give", "plate")
    assert rows[1]["destination"] == "table"
    table = hri("parse", "--file", str(f)).stdout.splitlines()
    assert table[0].split()[:3] == ["NO", "Object", "Action"] and len(table) == 4


@pytest.mark.parametrize("args", [("parse",), ("parse", "go left", "--file", "x.txt"),
                                  ("parse", "--file", "/no/such/file.txt"), ("parse", "--audio", "/no/such.wav")])
def test_bad_input_is_an_input_error(args):
    with pytest.raises(InputError):
        hri(*args)


def test_the_hri_command_prints_input_errors_on_one_line_and_exits_2():
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-m", "evaluation.cli", "parse", "--file", "/no/such/file.txt"],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("error: --file /no/such/file.txt") and len(proc.stderr.strip().splitlines()) == 1
