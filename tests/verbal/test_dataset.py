"""The command generator: determinism, label consistency, held-out families, the rule baseline."""

import pytest

from hri.errors import InputError
from hri.verbal.dataset import CommandGenerator, split, tokenize
from hri.verbal.families import FAMILIES, HELDOUT_FAMILIES, VALIDATION_FAMILIES
from hri.verbal.rules import RuleParser
from hri.verbal.vocabulary import NONE, SLOTS, Vocabulary


def test_same_seed_same_samples_other_seed_other_samples():
    a = CommandGenerator(seed=3).generate(2000)
    b = CommandGenerator(seed=3).generate(2000)
    c = CommandGenerator(seed=4).generate(2000)
    assert [(s.text, s.labels, s.family) for s in a] == [(s.text, s.labels, s.family) for s in b]
    assert [s.text for s in a] != [s.text for s in c]


def test_samples_are_unique_and_every_family_occurs():
    samples = CommandGenerator(seed=0).generate(6000)
    assert len({s.text for s in samples}) == len(samples) == 6000
    assert {s.family for s in samples} == set(FAMILIES)


def test_every_labelled_value_occurs_in_its_sentence_or_as_a_documented_synonym():
    vocab = Vocabulary.load()
    for s in CommandGenerator(vocab, seed=1).generate(8000):
        words = set(tokenize(s.text))
        for slot in SLOTS:
            label = s.labels[slot]
            assert label == NONE or label in vocab.labels[slot], (s, slot)
            if label != NONE:
                assert words & set(vocab.surface_forms(slot, label)), (s.text, slot, label)


def test_object_fillers_and_recipients_never_become_labels():
    vocab = Vocabulary.load()
    for s in CommandGenerator(vocab, seed=2).generate(3000):
        assert s.labels["object"] not in vocab.object_fillers
        assert s.labels["destination"] not in vocab.recipients


def test_a_source_place_is_not_a_destination():
    samples = [s for s in CommandGenerator(seed=0).generate(6000) if s.family == "take_from"]
    assert samples
    assert all(s.labels["destination"] == NONE for s in samples)
    assert sum(any(p in tokenize(s.text) for p in Vocabulary.load().labels["destination"]) for s in samples) == len(samples)


def test_split_holds_out_whole_families():
    samples = CommandGenerator(seed=0).generate(5000)
    sp = split(samples, test_fraction=0.1, seed=0)
    assert {s.family for s in sp.test_heldout} == set(HELDOUT_FAMILIES)
    assert not {s.family for s in sp.train + sp.test_random} & set(HELDOUT_FAMILIES)
    assert len(sp.train) + len(sp.test_random) + len(sp.test_heldout) == len(samples)
    assert not {s.text for s in sp.train} & {s.text for s in sp.test_random}
    # every label of every slot is still trained on
    vocab = Vocabulary.load()
    for slot in SLOTS:
        assert {s.labels[slot] for s in sp.train} == set(vocab.classes(slot)), slot


def test_validation_sets_are_disjoint_from_train_and_leave_the_test_sets_unchanged():
    samples = CommandGenerator(seed=0).generate(5000)
    plain = split(samples, test_fraction=0.1, seed=0)
    sp = split(samples, test_fraction=0.1, seed=0, validation_fraction=0.05, validation_families=VALIDATION_FAMILIES)
    assert [s.text for s in sp.test_random] == [s.text for s in plain.test_random]
    assert [s.text for s in sp.test_heldout] == [s.text for s in plain.test_heldout]
    assert not set(VALIDATION_FAMILIES) & set(HELDOUT_FAMILIES)
    assert {s.family for s in sp.validation_families} == set(VALIDATION_FAMILIES)
    assert not {s.family for s in sp.train + sp.validation_random} & set(VALIDATION_FAMILIES)
    train, val = {s.text for s in sp.train}, {s.text for s in sp.validation_random}
    assert val and not train & val and not (train | val) & {s.text for s in sp.test_random}
    assert abs(len(val) - 0.05 * (len(train) + len(val))) <= 1
    # the same samples as without validation sets, split three ways
    assert sorted(s.text for s in sp.train + sp.validation_random + sp.validation_families) == sorted(s.text for s in plain.train)
    # every label of every slot is still trained on when both validation sets are held out
    vocab = Vocabulary.load()
    for slot in SLOTS:
        assert {s.labels[slot] for s in sp.train} == set(vocab.classes(slot)), slot


def test_a_held_out_family_cannot_be_a_validation_family():
    samples = CommandGenerator(seed=0).generate(500)
    with pytest.raises(InputError, match="held-out"):
        split(samples, validation_families=(HELDOUT_FAMILIES[0],))


def test_tokenize_lowercases_and_drops_punctuation():
    assert tokenize("Hey Robot, bring me THAT red cup!!") == ["hey", "robot", "bring", "me", "that", "red", "cup"]
    assert tokenize("there's 3 €") == ["there's"]


def test_rule_baseline_on_the_paper_commands():
    rules = RuleParser()
    cmd = rules.parse("grab the large green box on your right")
    assert (cmd.action, cmd.object, cmd.attributes, cmd.position) == ("grab", "box", ["green", "large"], "right")
    assert rules.parse("put the jar on the table").destination == "table"
    assert rules.parse("take the cup from the table").destination is None
