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

from hri.verbal.dataset import PAPER_DATASET_SIZE, CommandGenerator, CommandSample, Splits, split, tokenize
from hri.verbal.model import CommandNet, TokenEncoder, count_parameters, predict_indices
from hri.verbal.vocabulary import SLOTS, Vocabulary


@dataclass(frozen=True)
class TrainConfig:
    """Everything that defines one training run; same config, same weights."""

    cell: str = "lstm"
    bidirectional: bool = True
    embed_dim: int = 64
    hidden_dim: int = 96
    epochs: int = 3
    batch_size: int = 256
    lr: float = 3e-3
    word_dropout: float = 0.25  # probability of replacing a training token by <unk>
    dropout: float = 0.0  # on the pooled features
    n_samples: int = PAPER_DATASET_SIZE
    test_fraction: float = 0.1
    max_len: int = 24
    seed: int = 0
    curve_samples: int = 4000  # per test split, for the per-epoch curves
    threads: int = 1  # more threads stall badly when the cores are shared


@dataclass
class TrainResult:
    model: CommandNet
    encoder: TokenEncoder
    classes: dict[str, tuple[str, ...]]
    config: TrainConfig
    n_params: int
    history: list[dict] = field(default_factory=list)  # one row per epoch
    metrics: dict = field(default_factory=dict)  # final, on the full test splits
    train_seconds: float = 0.0


def make_splits(config: TrainConfig, vocabulary: Vocabulary | None = None) -> Splits:
    """The deterministic dataset and its random / held-out-families splits for ``config``."""
    samples = CommandGenerator(vocabulary, seed=config.seed).generate(config.n_samples)
    return split(samples, config.test_fraction, seed=config.seed)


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
    return {"exact_match": float(all_ok.mean()), "per_slot": {s: float(v.mean()) for s, v in ok.items()}, "n": len(samples)}


def train(config: TrainConfig = TrainConfig(), splits: Splits | None = None, vocabulary: Vocabulary | None = None,
          progress: Callable[[dict], None] | None = None) -> TrainResult:
    """Train one network; ``progress`` receives each epoch's history row."""
    torch.set_num_threads(config.threads)
    torch.manual_seed(config.seed)
    vocabulary = vocabulary or Vocabulary.load()
    splits = splits or make_splits(config, vocabulary)
    classes = {s: vocabulary.classes(s) for s in SLOTS}
    train_tokens = [tokenize(x.text) for x in splits.train]
    encoder = TokenEncoder.fit(train_tokens, config.max_len)
    model = CommandNet(len(encoder.tokens), {s: len(c) for s, c in classes.items()}, config.cell,
                       config.bidirectional, config.embed_dim, config.hidden_dim, config.dropout)
    tokens, lengths = encoder.encode(train_tokens)
    targets = _targets(splits.train, classes)
    rng = np.random.default_rng(config.seed)
    curve = {name: [data[i] for i in rng.permutation(len(data))[: config.curve_samples]]
             for name, data in (("random", splits.test_random), ("heldout_templates", splits.test_heldout))}
    opt = torch.optim.Adam(model.parameters(), lr=config.lr)
    steps = config.epochs * ((len(tokens) + config.batch_size - 1) // config.batch_size)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=config.lr, total_steps=steps)
    loss_fn = nn.CrossEntropyLoss()
    gen = torch.Generator().manual_seed(config.seed)
    result = TrainResult(model, encoder, classes, config, count_parameters(model))
    t0 = time.perf_counter()
    for epoch in range(1, config.epochs + 1):
        model.train()
        order = torch.randperm(len(tokens), generator=gen)
        total, batches = 0.0, 0
        for i in range(0, len(order), config.batch_size):
            idx = order[i:i + config.batch_size]
            lens = lengths[idx]
            x = tokens[idx, : int(lens.max())].clone()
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
        row = {"epoch": epoch, "loss": total / batches, "seconds": time.perf_counter() - t0}
        for name, data in curve.items():
            m = evaluate(model, encoder, classes, data)
            row[f"exact_match.{name}"] = m["exact_match"]
            row[f"object.{name}"] = m["per_slot"]["object"]
        result.history.append(row)
        if progress:
            progress(row)
    result.train_seconds = time.perf_counter() - t0
    result.metrics = {"random": evaluate(model, encoder, classes, splits.test_random),
                      "heldout_templates": evaluate(model, encoder, classes, splits.test_heldout)}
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
                  "dropout": result.config.dropout},
        "train_config": asdict(result.config),
        "n_params": result.n_params,
        "train_seconds": round(result.train_seconds, 1),
        "history": result.history,
        "metrics": result.metrics,
    }
    meta_path = path.with_suffix(".json")
    meta_path.write_text(json.dumps(meta, indent=1))
    return path, meta_path
