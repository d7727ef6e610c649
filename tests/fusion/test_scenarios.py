"""The paper's Tables 6, 7 and 8, row by row."""

import pytest

from hri.errors import InputError
from hri.fusion.scenario import load_scenarios, run_scenario

SCENARIOS = load_scenarios()


def test_every_paper_row_is_a_scenario():
    ids = [s.id for s in SCENARIOS]
    assert len(ids) == 14 and len(set(ids)) == 14
    assert sum(i.startswith("table6.") for i in ids) == 6 and sum(i.startswith("table7.") for i in ids) == 8
    # where the table contradicts its own command, the scenario follows the words and says so
    by_id = {s.id: s for s in SCENARIOS}
    assert by_id["table7.looking.2"].slots["color"] == "blue" and "red" in by_id["table7.looking.2"].note
    assert by_id["table7.looking.4"].slots["action"] == "put" and "give" in by_id["table7.looking.4"].note


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda s: s.id)
def test_paper_row_with_given_slots(scenario):
    (outcome,) = run_scenario(scenario)
    assert outcome.passed, outcome.mismatches


def test_bad_scenario_file_names_the_problem(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[scenario]]\nid = "x"\ncommands = ["bring it"]\nparsed = { action = "bring", colour = "red" }\n'
                   'expect = { object = "a" }\nobjects = [{ id = "a", name = "cup", center_px = [1, 2] }]\n')
    with pytest.raises(InputError, match=r"bad.toml: scenario 'x'.parsed: unknown slot.*colour"):
        load_scenarios(bad)
    bad.write_text('[[scenario]]\nid = "x"\ncommands = ["bring it"]\nparsed = { action = "bring" }\n'
                   'expect = { object = "a" }\npointed = "b"\nobjects = [{ id = "a", name = "cup", center_px = [1, 2] }]\n')
    with pytest.raises(InputError, match=r"pointed: 'b' is not an object"):
        load_scenarios(bad)
    with pytest.raises(InputError, match="not found"):
        load_scenarios(tmp_path / "missing.toml")
