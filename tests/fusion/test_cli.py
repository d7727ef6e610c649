"""`hri fuse` on the paper's scenario file: JSON output and one-line errors."""

import json
import subprocess
import sys

from typer.testing import CliRunner

from evaluation.cli import app
from hri.fusion.scenario import PAPER_SCENARIOS

runner = CliRunner()


def test_fuse_scenario_given_slots_json():
    result = runner.invoke(app, ["fuse", "--scenario", str(PAPER_SCENARIOS), "--id", "table6.pointing.3", "--given-slots", "--json"])
    assert result.exit_code == 0, result.output
    (line,) = result.output.strip().splitlines()
    record = json.loads(line)
    assert record["passed"] and record["pointed"] == "cheez-it"
    assert record["result"]["type"] == "task" and record["result"]["object_id"] == "cheez-it"


def test_fuse_every_scenario_prints_one_line_each():
    result = runner.invoke(app, ["fuse", "--scenario", str(PAPER_SCENARIOS), "--given-slots", "--json"])
    records = [json.loads(line) for line in result.output.strip().splitlines()]
    assert len(records) == 14 and all(r["passed"] for r in records)
    assert sum(r["result"]["type"] == "feedback" for r in records) == 4


def test_fuse_bad_input_is_one_line_and_exit_2(tmp_path):
    cmd = [sys.executable, "-m", "evaluation.cli", "fuse", "--scenario", str(tmp_path / "nope.toml"), "--given-slots"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stderr.strip().count("\n") == 0 and "not found" in proc.stderr
    proc = subprocess.run([sys.executable, "-m", "evaluation.cli", "fuse", "--scenario", str(PAPER_SCENARIOS),
                           "--id", "nope", "--given-slots"], capture_output=True, text=True)
    assert proc.returncode == 2 and "--id nope" in proc.stderr


def test_fuse_a_new_command_on_a_scenario_view():
    # the view of Table 6 without its cues; the shipped parser reads the text
    result = runner.invoke(app, ["fuse", "--scenario", str(PAPER_SCENARIOS), "--id", "table6.not_pointing.1",
                                 "--command", "bring me the book on the left", "--json"])
    assert result.exit_code == 0, result.output
    record = json.loads(result.output)
    assert record["parsed"]["object"] == "book" and record["parsed"]["position"] == "left"
    assert record["result"]["object_id"] == "book-1" and record["result"]["decided_by"] == "speech"
    pointed = runner.invoke(app, ["fuse", "--scenario", str(PAPER_SCENARIOS), "--id", "table6.not_pointing.1",
                                  "--command", "bring me the book on the left", "--pointed", "cheez-it", "--json"])
    assert json.loads(pointed.output)["result"]["object_id"] == "cheez-it"
