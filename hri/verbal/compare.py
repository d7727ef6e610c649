"""The architecture comparison of Table 3 / Figure 20: RNN, GRU and LSTM, each uni- and bidirectional."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hri.verbal.dataset import CommandSample
from hri.verbal.rules import RuleParser
from hri.verbal.vocabulary import NONE, SLOTS

if TYPE_CHECKING:
    from hri.verbal.train import TrainConfig

ARCHITECTURES = (("rnn", False), ("rnn", True), ("gru", False), ("gru", True), ("lstm", False), ("lstm", True))


def architecture_name(cell: str, bidirectional: bool) -> str:
    """Table 3's naming: RNN, RNN_Bi, GRU, ..."""
    return cell.upper() + ("_Bi" if bidirectional else "")


def rule_baseline_metrics(samples: list[CommandSample]) -> dict:
    """Per-slot accuracy and all-slot exact match of `RuleParser` on ``samples``."""
    parsed = RuleParser().parse_many([s.text for s in samples])
    ok = {slot: np.array([(getattr(p, slot) or NONE) == s.labels[slot] for p, s in zip(parsed, samples)]) for slot in SLOTS}
    all_ok = np.logical_and.reduce([ok[s] for s in SLOTS])
    return {"exact_match": float(all_ok.mean()), "per_slot": {s: float(v.mean()) for s, v in ok.items()}, "n": len(samples)}


def compare_architectures(config: "TrainConfig | None" = None, progress=None) -> dict:
    """Train the six architectures (single networks) with the same data and budget (default
    ``TrainConfig(n_samples=60000, epochs=4)``); returns a JSON-ready dict. (torch is imported
    here, not with the module, so that `comparison_markdown` in a report costs no torch import.)"""
    from hri.verbal.train import TrainConfig, make_splits, train, training_samples

    config = replace(config if config is not None else TrainConfig(n_samples=60000, epochs=4), ensemble=1)
    splits = make_splits(config)
    out = {"config": {k: getattr(config, k) for k in ("n_samples", "epochs", "batch_size", "lr", "embed_dim",
                                                        "hidden_dim", "word_dropout", "unk_insert", "rotate",
                                                        "pooling", "train_on_validation", "seed", "model_seed")},
           "n_train": len(training_samples(config, splits)), "n_test_random": len(splits.test_random),
           "n_test_heldout": len(splits.test_heldout), "heldout_families": list(splits.heldout_families),
           "models": {}}
    for cell, bi in ARCHITECTURES:
        name = architecture_name(cell, bi)
        result = train(replace(config, cell=cell, bidirectional=bi), splits,
                       progress=(lambda row, name=name: progress(name, row)) if progress else None)
        out["models"][name] = {"n_params": result.n_params, "train_seconds": round(result.train_seconds, 1),
                               "history": result.history, "metrics": result.metrics}
    out["baseline"] = {"random": rule_baseline_metrics(splits.test_random),
                       "heldout_templates": rule_baseline_metrics(splits.test_heldout)}
    return out


def comparison_markdown(result: dict) -> str:
    """Markdown table of parameter counts and final accuracies (percent)."""
    cfg = result["config"]
    lines = [f"Same data and budget for every model: {cfg['n_samples']} generated commands "
             f"({result['n_train']} train, {result['n_test_random']} random test, {result['n_test_heldout']} "
             f"held-out-family test), {cfg['epochs']} epochs, batch {cfg['batch_size']}, embedding {cfg['embed_dim']}, "
             f"hidden {cfg['hidden_dim']}, word dropout {cfg['word_dropout']}, <unk> insertion {cfg.get('unk_insert', 0.0)}, "
             f"rotation {cfg.get('rotate', 0.0)}, seed {cfg['seed']}.", "",
             "| model | parameters | train s | exact match random % | exact match held-out % | "
             + " | ".join(f"{s} held-out %" for s in SLOTS) + " |",
             "|---" * (5 + len(SLOTS)) + "|"]
    rows = [(name, m["n_params"], m["train_seconds"], m["metrics"]) for name, m in result["models"].items()]
    rows.append(("rule baseline", 0, 0.0, result["baseline"]))
    for name, n_params, secs, met in rows:
        lines.append(f"| {name} | {n_params:,} | {secs:.0f} | {100 * met['random']['exact_match']:.2f} | "
                     f"{100 * met['heldout_templates']['exact_match']:.2f} | "
                     + " | ".join(f"{100 * met['heldout_templates']['per_slot'][s]:.2f}" for s in SLOTS) + " |")
    return "\n".join(lines) + "\n"


def plot_comparison(result: dict, path: str | Path) -> Path:
    """Figure 20 style: (a) training loss, (b) all-slot exact match, (c) object accuracy, per epoch."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for name, m in result["models"].items():
        ep = [h["epoch"] for h in m["history"]]
        axes[0].plot(ep, [h["loss"] for h in m["history"]], marker="o", label=name)
        line, = axes[1].plot(ep, [h["exact_match.random"] for h in m["history"]], marker="o", label=f"{name} random")
        axes[1].plot(ep, [h["exact_match.heldout_templates"] for h in m["history"]], ls="--", color=line.get_color())
        line, = axes[2].plot(ep, [h["object.random"] for h in m["history"]], marker="o", label=name)
        axes[2].plot(ep, [h["object.heldout_templates"] for h in m["history"]], ls="--", color=line.get_color())
    for ax, title in zip(axes, ("(a) training loss (mean CE over heads)",
                                "(b) all-slot exact match (solid random, dashed held-out)",
                                "(c) object accuracy (solid random, dashed held-out)")):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("epoch")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def write_comparison(result: dict, out_dir: str | Path) -> dict[str, Path]:
    """Write comparison.json, comparison.png and comparison.md into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"json": out_dir / "comparison.json", "png": out_dir / "comparison.png", "md": out_dir / "comparison.md"}
    paths["json"].write_text(json.dumps(result, indent=1))
    plot_comparison(result, paths["png"])
    paths["md"].write_text("# Architecture comparison (Table 3, Figure 20)\n\n" + comparison_markdown(result)
                           + "\n![curves](comparison.png)\n")
    return paths
