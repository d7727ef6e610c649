"""Training and evaluating the command network on the generated dataset (CPU, minutes)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch import nn

from hri.errors import InputError
from hri.verbal.dataset import PAPER_DATASET_SIZE, CommandGenerator, CommandSample, Splits, split, tokenize
from hri.verbal.families import VALIDATION_FAMILIES
from hri.verbal.model import CELLS, POOLINGS, CommandEnsemble, CommandNet, TokenEncoder, count_parameters, predict_indices
from hri.verbal.vocabulary import SLOTS, Vocabulary


@dataclass(frozen=True)
class TrainConfig:
    """Everything that defines one training run; same config, same weights.

    The defaults are the shipped parser's. Word dropout, <unk> insertion, rotation, pooling, epochs and
    the ensemble size were chosen on the validation sets (`VALIDATION_FAMILIES` and the random
    validation slice, held out with ``train_on_validation=False``); the shipped model is then
    trained on them too.
    """

    cell: str = "lstm"
    bidirectional: bool = True
    embed_dim: int = 64
    hidden_dim: int = 96
    epochs: int = 3
    batch_size: int = 256
    lr: float = 3e-3
    word_dropout: float = 0.0  # probability of replacing a training token by <unk>
    unk_insert: float = 0.5  # probability of inserting 1-3 <unk> tokens at a random place of a training sentence
    rotate: float = 0.3  # probability of cutting a training sentence at a random word and swapping the two parts
    dropout: float = 0.0  # on the pooled features
    pooling: str = "max"  # "max" or "attention" over the words
    n_samples: int = PAPER_DATASET_SIZE
    test_fraction: float = 0.1
    validation_fraction: float = 0.05  # random validation slice of the training families
    train_on_validation: bool = True  # False: hold the validation sets out (model selection); True: train on them
    ensemble: int = 2  # networks trained from model seeds model_seed, model_seed + 1, ...; their log-probabilities averaged
    max_len: int = 24
    seed: int = 0  # of the generated dataset and its splits
    model_seed: int = 0  # of the initial weights, batch order and training noise
    curve_samples: int = 4000  # per evaluation set, for the per-epoch curves
    threads: int = 1  # more threads stall badly when the cores are shared

    def __post_init__(self) -> None:
        # checked here, before minutes of dataset generation, not when the network is built
        if self.cell not in CELLS:
            raise InputError(f"cell must be one of {sorted(CELLS)}, got {self.cell!r}")
        if self.pooling not in POOLINGS:
            raise InputError(f"pooling must be one of {list(POOLINGS)}, got {self.pooling!r}")


@dataclass
class TrainResult:
    model: CommandNet | CommandEnsemble
    encoder: TokenEncoder
    classes: dict[str, tuple[str, ...]]
    config: TrainConfig
    n_params: int
    history: list[dict] = field(default_factory=list)  # one row per epoch (and ensemble member)
    metrics: dict = field(default_factory=dict)  # final, on every set never trained on (`evaluation_sets`)
    train_seconds: float = 0.0


def make_splits(config: TrainConfig, vocabulary: Vocabulary | None = None) -> Splits:
    """The deterministic dataset and its train / validation / random-test / held-out-families splits.

    The test sets depend only on ``n_samples``, ``test_fraction`` and ``seed``.
    """
    samples = CommandGenerator(vocabulary, seed=config.seed).generate(config.n_samples)
    return split(samples, config.test_fraction, seed=config.seed, validation_fraction=config.validation_fraction,
                 validation_families=VALIDATION_FAMILIES)


def training_samples(config: TrainConfig, splits: Splits) -> list[CommandSample]:
    """What ``config`` trains on: ``splits.train``, plus both validation sets if ``train_on_validation``."""
    if config.train_on_validation:
        return splits.train + splits.validation_random + splits.validation_families
    return splits.train


def evaluation_sets(config: TrainConfig, splits: Splits) -> dict[str, list[CommandSample]]:
    """Named sets that ``config`` never trained on: the validation sets if held out, then the tests."""
    sets = {}
    if not config.train_on_validation:
        sets = {"validation_random": splits.validation_random, "validation_families": splits.validation_families}
    return {**sets, "random": splits.test_random, "heldout_templates": splits.test_heldout}


def _targets(samples: list[CommandSample], classes: dict[str, tuple[str, ...]]) -> dict[str, torch.Tensor]:
    index = {s: {c: i for i, c in enumerate(cs)} for s, cs in classes.items()}
    return {s: torch.tensor([index[s][x.labels[s]] for x in samples], dtype=torch.int64) for s in classes}


def evaluate(model: CommandNet, encoder: TokenEncoder, classes: dict[str, tuple[str, ...]],
             samples: list[CommandSample]) -> dict:
    """Per-slot accuracy and all-slot exact match (fractions in [0, 1])."""
    pred = predict_indices(model, encoder, [x.text for x in samples])
    truth = _targets(samples, classes)
    ok = {s: pred[s] == truth[s].numpy() for s in classes}
    all_ok = np.logical_and.reduce([ok[s] for s in classes])
    families = np.array([x.family for x in samples])
    return {"exact_match": float(all_ok.mean()), "per_slot": {s: float(v.mean()) for s, v in ok.items()},
            "per_family": {str(f): float(all_ok[families == f].mean()) for f in sorted(set(families))}, "n": len(samples)}


def _augment(rows: list[list[int]], rng: np.random.Generator, config: TrainConfig) -> list[list[int]]:
    """Training-time noise on token indices, labels unchanged: rotation, then <unk> insertion (word
    dropout is applied on the batch tensor)."""
    if config.unk_insert <= 0 and config.rotate <= 0:
        return rows
    out = []
    for r in rows:
        if len(r) > 1 and rng.random() < config.rotate:
            cut = int(rng.integers(1, len(r)))
            r = r[cut:] + r[:cut]
        if rng.random() < config.unk_insert:
            at = int(rng.integers(len(r) + 1))
            r = r[:at] + [1] * int(rng.integers(1, 4)) + r[at:]
        out.append(r[: config.max_len])
    return out


def _train_member(config: TrainConfig, model_seed: int, n_tokens: int, rows: list[list[int]],
                  targets: dict[str, torch.Tensor], classes: dict[str, tuple[str, ...]],
                  on_epoch: Callable[[CommandNet, int, float], None]) -> CommandNet:
    """One network trained on ``rows`` (token indices) from ``model_seed``; ``on_epoch(model, epoch, mean loss)``."""
    torch.manual_seed(model_seed)
    model = CommandNet(n_tokens, {s: len(c) for s, c in classes.items()}, config.cell, config.bidirectional,
                       config.embed_dim, config.hidden_dim, config.dropout, config.pooling)
    opt = torch.optim.Adam(model.parameters(), lr=config.lr)
    steps = config.epochs * ((len(rows) + config.batch_size - 1) // config.batch_size)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=config.lr, total_steps=steps)
    loss_fn = nn.CrossEntropyLoss()
    gen = torch.Generator().manual_seed(model_seed)
    aug_rng = np.random.default_rng([model_seed, 1])
    for epoch in range(1, config.epochs + 1):
        model.train()
        order = torch.randperm(len(rows), generator=gen)
        total, batches = 0.0, 0
        for i in range(0, len(order), config.batch_size):
            idx = order[i:i + config.batch_size]
            batch = _augment([rows[j] for j in idx.tolist()], aug_rng, config)
            lens = torch.tensor([len(r) for r in batch], dtype=torch.int64)
            x = torch.zeros((len(batch), int(lens.max())), dtype=torch.int64)
            for k, r in enumerate(batch):
                x[k, : len(r)] = torch.tensor(r, dtype=torch.int64)
            if config.word_dropout > 0:
                drop = (torch.rand(x.shape, generator=gen) < config.word_dropout) & (x > 1)
                x[drop] = 1
            logits = model(x, lens)
            loss = sum(loss_fn(logits[s], targets[s][idx]) for s in classes) / len(classes)  # mean over heads
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss.detach())
            batches += 1
        on_epoch(model, epoch, total / batches)
    return model.eval()


def train(config: TrainConfig = TrainConfig(), splits: Splits | None = None, vocabulary: Vocabulary | None = None,
          progress: Callable[[dict], None] | None = None) -> TrainResult:
    """Train one network (or an ensemble of ``config.ensemble``); ``progress`` receives each history row.

    History rows (per member and epoch) and final metrics are measured on the sets the model never
    trained on (`evaluation_sets`).
    """
    if config.ensemble < 1:
        raise InputError(f"ensemble must be >= 1, got {config.ensemble}")
    torch.set_num_threads(config.threads)
    vocabulary = vocabulary or Vocabulary.load()
    splits = splits or make_splits(config, vocabulary)
    classes = {s: vocabulary.classes(s) for s in SLOTS}
    train_samples = training_samples(config, splits)
    train_tokens = [tokenize(x.text) for x in train_samples]
    encoder = TokenEncoder.fit(train_tokens, config.max_len)
    rows = [[encoder.index[t] for t in toks[: config.max_len]] for toks in train_tokens]
    targets = _targets(train_samples, classes)
    rng = np.random.default_rng(config.seed)
    eval_sets = {name: data for name, data in evaluation_sets(config, splits).items() if data}
    curve = {name: [data[i] for i in rng.permutation(len(data))[: config.curve_samples]] for name, data in eval_sets.items()}
    history: list[dict] = []
    t0 = time.perf_counter()

    def on_epoch(member: int, model: CommandNet, epoch: int, loss: float) -> None:
        row = {"member": member, "epoch": epoch, "loss": loss, "seconds": time.perf_counter() - t0}
        for name, data in curve.items():
            m = evaluate(model, encoder, classes, data)
            row[f"exact_match.{name}"] = m["exact_match"]
            row[f"object.{name}"] = m["per_slot"]["object"]
        history.append(row)
        if progress:
            progress(row)

    members = [_train_member(config, config.model_seed + k, len(encoder.tokens), rows, targets, classes,
                             lambda model, epoch, loss, k=k: on_epoch(k, model, epoch, loss))
               for k in range(config.ensemble)]
    model = members[0] if len(members) == 1 else CommandEnsemble(members)
    result = TrainResult(model, encoder, classes, config, count_parameters(model), history)
    result.train_seconds = time.perf_counter() - t0
    result.metrics = {name: evaluate(model, encoder, classes, data) for name, data in eval_sets.items()}
    return result


def save_checkpoint(result: TrainResult, path: str | Path) -> tuple[Path, Path]:
    """Write the state dict (``path``, torch.save) and its vocabulary/config (``path`` with .json)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(result.model.state_dict(), path)
    meta = {
        "tokens": result.encoder.tokens,
        "max_len": result.encoder.max_len,
        "classes": {s: list(c) for s, c in result.classes.items()},
        "model": {"cell": result.config.cell, "bidirectional": result.config.bidirectional,
                  "embed_dim": result.config.embed_dim, "hidden_dim": result.config.hidden_dim,
                  "dropout": result.config.dropout, "pooling": result.config.pooling},
        "ensemble": result.config.ensemble,
        "train_config": asdict(result.config),
        "n_params": result.n_params,
        "train_seconds": round(result.train_seconds, 1),
        "history": result.history,
        "metrics": result.metrics,
    }
    meta_path = path.with_suffix(".json")
    meta_path.write_text(json.dumps(meta, indent=1))
    return path, meta_path
