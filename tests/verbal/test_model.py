"""The command network, the shipped checkpoint and the task queue."""

import json
from dataclasses import replace

import pytest
import torch

from hri.errors import InputError
from hri.verbal.command import ParsedCommand
from hri.verbal.model import CommandEnsemble, CommandNet, TokenEncoder, count_parameters
from hri.verbal.parser import DEFAULT_CHECKPOINT, CommandParser
from hri.verbal.queue import CommandQueue
from hri.verbal.train import TrainConfig, save_checkpoint, train

SLOT_SIZES = {"action": 21, "object": 24, "color": 12, "size": 4, "position": 6, "destination": 11}


@pytest.mark.parametrize("cell", ["rnn", "gru", "lstm"])
@pytest.mark.parametrize("bidirectional", [False, True])
def test_forward_gives_one_logit_row_per_command_per_slot(cell, bidirectional):
    net = CommandNet(50, SLOT_SIZES, cell=cell, bidirectional=bidirectional, embed_dim=8, hidden_dim=6)
    enc = TokenEncoder.fit([["bring", "me", "the", "cup"], ["go", "left"]], max_len=5)
    tokens, lengths = enc.encode([["bring", "me", "the", "cup"], ["go", "left"], ["unseen"], []])
    assert tokens.shape == (4, 4) and lengths.tolist() == [4, 2, 1, 1]
    assert tokens[2, 0] == 1 and tokens[3, 0] == 1  # <unk>
    out = net(tokens, lengths)
    assert set(out) == set(SLOT_SIZES)
    for slot, n in SLOT_SIZES.items():
        assert out[slot].shape == (4, n)


@pytest.mark.parametrize("pooling", ["max", "attention"])
def test_padding_does_not_change_the_output(pooling):
    torch.manual_seed(0)
    net = CommandNet(20, SLOT_SIZES, hidden_dim=6, embed_dim=8, pooling=pooling).eval()
    short = net(torch.tensor([[3, 4, 5]]), torch.tensor([3]))
    padded = net(torch.tensor([[3, 4, 5, 0, 0]]), torch.tensor([3]))
    for slot in SLOT_SIZES:
        torch.testing.assert_close(short[slot], padded[slot])


def test_unknown_pooling_is_an_input_error():
    with pytest.raises(InputError, match="pooling"):
        CommandNet(20, SLOT_SIZES, pooling="mean")


def test_ensemble_averages_the_members_log_probabilities():
    torch.manual_seed(0)
    members = [CommandNet(20, SLOT_SIZES, hidden_dim=6, embed_dim=8).eval() for _ in range(3)]
    tokens, lengths = torch.tensor([[3, 4, 5], [6, 7, 0]]), torch.tensor([3, 2])
    out = CommandEnsemble(members)(tokens, lengths)
    for slot in SLOT_SIZES:
        expected = sum(m(tokens, lengths)[slot].log_softmax(-1) for m in members) / 3
        torch.testing.assert_close(out[slot], expected)
    assert count_parameters(CommandEnsemble(members)) == 3 * count_parameters(members[0])


def test_selection_run_holds_validation_out_and_an_ensemble_checkpoint_round_trips(tmp_path):
    config = TrainConfig(n_samples=2000, epochs=1, embed_dim=8, hidden_dim=8, ensemble=2, unk_insert=0.5, rotate=0.3,
                         train_on_validation=False)
    result = train(config)
    assert set(result.metrics) == {"validation_random", "validation_families", "random", "heldout_templates"}
    assert [(h["member"], h["epoch"]) for h in result.history] == [(0, 1), (1, 1)]
    assert isinstance(result.model, CommandEnsemble)
    pt, _ = save_checkpoint(result, tmp_path / "p.pt")
    loaded = CommandParser.load(pt)
    texts = ["give me the plate", "go left", "put the jar on the table"]
    assert loaded.parse_many(texts) == CommandParser(result.model, result.encoder, result.classes).parse_many(texts)
    final = train(TrainConfig(n_samples=2000, epochs=1, embed_dim=8, hidden_dim=8))
    assert set(final.metrics) == {"random", "heldout_templates"}  # trained on the validation sets


def test_same_config_same_weights_with_training_noise():
    config = TrainConfig(n_samples=1500, epochs=1, embed_dim=8, hidden_dim=8, ensemble=1, unk_insert=0.5, rotate=0.5,
                         word_dropout=0.2)
    a, b = train(config).model.state_dict(), train(config).model.state_dict()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    other = train(replace(config, model_seed=1)).model.state_dict()
    assert not torch.equal(a["embedding.weight"], other["embedding.weight"])


def test_bidirectional_lstm_has_more_parameters_than_unidirectional():
    uni = count_parameters(CommandNet(100, SLOT_SIZES, cell="lstm", bidirectional=False))
    bi = count_parameters(CommandNet(100, SLOT_SIZES, cell="lstm", bidirectional=True))
    rnn = count_parameters(CommandNet(100, SLOT_SIZES, cell="rnn", bidirectional=True))
    assert rnn < bi and uni < bi


@pytest.fixture(scope="module")
def parser():
    return CommandParser.load()


@pytest.mark.parametrize("text,expected", [
    ("give me the plate", dict(action="give", object="plate")),
    ("bring me that red cup", dict(action="bring", object="cup", color="red")),
    ("go left", dict(action="go", position="left")),
    ("grab the large green box on your right", dict(action="grab", object="box", color="green", size="large", position="right")),
    ("put the jar on the table", dict(action="put", object="jar", destination="table")),
])
def test_shipped_checkpoint_parses_the_paper_figure_18_commands(parser, text, expected):
    assert parser.parse(text) == ParsedCommand(**expected)


def test_attributes_are_colour_then_size(parser):
    assert parser.parse("grab the large green box on your right").attributes == ["green", "large"]
    assert parser.parse("give me the plate").attributes == []


def test_unknown_words_and_odd_input_never_crash(parser):
    out = parser.parse_many(["xyzzy frobnicate the qwerty", "", "!!!", "bring me the cup " * 30, "BRING ME THE RED CUP"])
    assert out[1] == ParsedCommand() and out[2] == ParsedCommand()
    assert out[4] == parser.parse("bring me the red cup")
    assert all(isinstance(c, ParsedCommand) for c in out)


def test_a_place_taken_from_is_not_a_destination(parser):
    assert parser.parse("take the cup from the table").destination is None
    assert parser.parse("bring me the book from the shelf").destination is None
    assert parser.parse("bring the book to the shelf").destination == "shelf"


def test_checkpoint_vocabulary_is_json_and_weights_load_without_pickle():
    meta = json.loads(DEFAULT_CHECKPOINT.with_suffix(".json").read_text())
    assert meta["tokens"][:2] == ["<pad>", "<unk>"]
    state = torch.load(DEFAULT_CHECKPOINT, weights_only=True)
    assert all(isinstance(v, torch.Tensor) for v in state.values())
    assert DEFAULT_CHECKPOINT.stat().st_size < 2_000_000


def test_missing_checkpoint_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="cannot load"):
        CommandParser.load(tmp_path / "nope.pt")


def test_queue_keeps_arrival_order_and_prints_figure_19(parser):
    texts = ["give me the plate", "bring me that red cup", "go left", "grab the large green box on your right",
             "put the jar on the table"]
    q = CommandQueue()
    for t in texts:
        q.push(parser.parse(t), t)
    lines = q.table().splitlines()
    assert lines[0].split() == ["NO", "Object", "Action", "Attributes", "Position", "Destination"]
    assert lines[1].split() == ["1", "plate", "give", "None", "None", "None"]
    assert lines[2].split() == ["2", "cup", "bring", "[red]", "None", "None"]
    assert lines[3].split() == ["3", "None", "go", "None", "left", "None"]
    assert lines[4].split() == ["4", "box", "grab", "[green,", "large]", "right", "None"]
    assert lines[5].split() == ["5", "jar", "put", "None", "None", "table"]
    first = q.pop()
    assert first.number == 1 and first.text == "give me the plate" and len(q) == 4
    assert [t.number for t in q] == [2, 3, 4, 5]
