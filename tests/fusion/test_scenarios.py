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


def test_paper_rows_from_text_through_the_shipped_parser():
    from hri.verbal.parser import CommandParser

    parser = CommandParser.load()
    for scenario in SCENARIOS:
        given, *from_text = run_scenario(scenario, parser=parser)
        assert len(from_text) == len(scenario.commands)
        for outcome in from_text:
            assert outcome.passed, (scenario.id, outcome.text, outcome.mismatches)


def test_a_parse_that_differs_from_the_given_slots_fails_the_row():
    class Deaf:  # drops the colour word, as a transcription might
        def parse(self, text):
            from hri.verbal.command import ParsedCommand

            return ParsedCommand(action="bring", object="book")

    scenario = next(s for s in SCENARIOS if s.id == "table6.not_pointing.2")
    given, from_text = run_scenario(scenario, parser=Deaf())
    assert given.passed and not from_text.passed
    assert any("parse color" in m for m in from_text.mismatches) and any("feedback" in m for m in from_text.mismatches)
