"""Suite `verbal`: the command parser on the generated test sets, the rule baseline, parse time,
and speech (espeak-ng -> speech recognizer -> parser) over voices, speeds and noise levels.

The parser and recognizer are the registries' (``--set parser=NAME``, ``--set speech=NAME``,
`evaluation.modules`): by default the shipped Bi-LSTM checkpoint and pocketsphinx.

The test sets are regenerated deterministically (the generator seed of the shipped checkpoint's
training config), so the numbers are for commands the checkpoint never trained on: a random split
of the trained template families and every command of the held-out families. Nothing is trained
here; the architecture comparison (Table 3 / Figure 20) is read from the committed output of
`hri verbal compare` in hri/verbal/data/comparison/.

Cached on disk (`hri.verbal.cache`, ``.cache/`` in the repository): the regenerated test sets, the
recogniser's language model, and each speech case's transcripts, keyed on the synthesis inputs,
espeak-ng's files (`evaluation.speech_synth.engine_identity`) and the recogniser's
``cache_identity`` (a recogniser without one, e.g. a plugin's, is run every time). A warm cache
skips synthesis and recognition, never the parser: the rows are the same either way.
"""

from __future__ import annotations

import json
import shutil
import statistics
import time
from pathlib import Path

import numpy as np

from evaluation import modules
from evaluation.context import Context, ContextSuite
from evaluation.suite import SuiteOptions
from hri.interfaces import call_parser, call_recognizer
from hri.verbal.vocabulary import DATA_DIR, NONE, SLOTS

COMPARISON_DIR = DATA_DIR / "comparison"
# The shipped checkpoint's metadata (`hri.verbal.parser.DEFAULT_CHECKPOINT` with .json), named here
# so that enumerating the cases and writing the report do not import torch (seconds).
CHECKPOINT_META = DATA_DIR / "parser.json"
SPLITS = ("random", "heldout_templates")
CHUNK = 4000
VOICES, SPEEDS, NOISES = ("en-us", "en", "en-us+f3"), (140, 180), (None, 20, 10)
QUICK_CONDITIONS = (("en-us", 160, None), ("en-us", 160, 20))

def _parser(ctx: Context):
    import torch

    torch.set_num_threads(1)  # one small sequence at a time: more threads only add stalls on shared cores
    return modules.module(ctx, "parser")


def checkpoint_test_sets() -> dict:
    """The shipped checkpoint's test sets, regenerated from its training config (seconds of
    generation; kept in the on-disk cache `hri.verbal.cache`, keyed on the config and the bytes of
    the generator's code and vocabulary)."""
    from hri.verbal import cache
    from hri.verbal.dataset import GENERATOR_FILES, CommandSample
    from hri.verbal.vocabulary import DEFAULT_VOCABULARY

    cfg = json.loads(CHECKPOINT_META.read_text())["train_config"]
    params = {k: cfg[k] for k in ("n_samples", "test_fraction", "seed")}
    code = DATA_DIR.parent  # hri/verbal
    inputs = {**params, **cache.python_identity(), "code": cache.file_digest(
        *GENERATOR_FILES, code / "vocabulary.py", code / "train.py", DEFAULT_VOCABULARY)}
    sets = cache.cached("verbal-test-sets", inputs, lambda: _generate_test_sets(params))
    return {name: [CommandSample(text, labels, family) for text, labels, family in samples]
            for name, samples in sets.items()}


def _generate_test_sets(params: dict) -> dict:
    from hri.verbal.train import TrainConfig, make_splits

    sp = make_splits(TrainConfig(**params))
    return {name: [[s.text, s.labels, s.family] for s in samples]
            for name, samples in (("random", sp.test_random), ("heldout_templates", sp.test_heldout))}


def _splits(ctx: Context) -> dict:
    return ctx.memo(("splits",), checkpoint_test_sets)


def _checkpoint_note() -> str:
    """One sentence on how the shipped checkpoint was trained and selected."""
    from hri.verbal.families import VALIDATION_FAMILIES

    cfg = json.loads(CHECKPOINT_META.read_text())["train_config"]
    k = cfg.get("ensemble", 1)
    return (f"The checkpoint is {'one network' if k == 1 else f'the average of {k} networks trained from different seeds'}, "
            f"{cfg['epochs']} epochs, word dropout {cfg['word_dropout']}, <unk> insertion {cfg.get('unk_insert', 0.0)}, "
            f"rotation {cfg.get('rotate', 0.0)}, {cfg.get('pooling', 'max')} pooling; these settings were chosen on "
            f"validation families ({', '.join(VALIDATION_FAMILIES)}) held out of training, never on the test sets.")


def _recognizer(ctx: Context):
    return modules.module(ctx, "speech")


def _subsample(samples: list, n: int, seed: int) -> list:
    idx = np.sort(np.random.default_rng(seed).permutation(len(samples))[:n])
    return [samples[i] for i in idx]


def _utterances(sp: dict, seed: int, n: int) -> list:
    """``n`` of the test sets ``sp``'s commands for speech, alternating random-split and
    held-out-family commands."""
    a, b = _subsample(sp["random"], n, seed + 11), _subsample(sp["heldout_templates"], n, seed + 12)
    rng = np.random.default_rng(seed + 13)
    picks = [x for pair in zip(a, b) for x in pair]
    return [picks[i] for i in np.sort(rng.permutation(len(picks))[:n])]


def _matches(cmd, sample) -> dict[str, bool]:
    return {s: (getattr(cmd, s) or NONE) == sample.labels[s] for s in SLOTS}


class VerbalSuite(ContextSuite):
    name = "verbal"

    def cases(self, options: SuiteOptions) -> list[dict]:
        seed = options.seed
        cases = []
        test_sets = None if options.quick else checkpoint_test_sets()
        for split_name in SPLITS:
            if options.quick:
                cases.append({"case_id": f"text/{split_name}/quick", "kind": "text", "split": split_name,
                              "subsample": 500, "chunk": 0, "seed": seed})
            else:
                n = len(test_sets[split_name])
                for c in range((n + CHUNK - 1) // CHUNK):
                    cases.append({"case_id": f"text/{split_name}/{c:03d}", "kind": "text", "split": split_name,
                                  "subsample": None, "chunk": c, "seed": seed})
        cases.append({"case_id": "timing", "kind": "timing", "n": 100 if options.quick else 500, "seed": seed})
        conditions = QUICK_CONDITIONS if options.quick else [(v, s, n) for v in VOICES for s in SPEEDS for n in NOISES]
        for voice, speed, noise in conditions:
            cases.append({"case_id": f"speech/{voice}/{speed}/{'clean' if noise is None else f'{noise}db'}",
                          "kind": "speech", "voice": voice, "speed": speed, "noise_db": noise,
                          "n": 3 if options.quick else 20, "seed": seed})
        return cases

    def run_case(self, case: dict, ctx: Context) -> dict:
        return {"text": self._text, "timing": self._timing, "speech": self._speech}[case["kind"]](case, ctx)

    def _text(self, case: dict, ctx: Context) -> dict:
        from hri.verbal.rules import RuleParser

        data = _splits(ctx)[case["split"]]
        if case["subsample"]:
            data = _subsample(data, case["subsample"], case["seed"])
        else:
            data = data[case["chunk"] * CHUNK:(case["chunk"] + 1) * CHUNK]
        parsed = modules.parse_all(_parser(ctx), [s.text for s in data])
        base = RuleParser().parse_many([s.text for s in data])
        row = {"kind": "text", "split": case["split"], "n": len(data)}
        ok = [_matches(p, s) for p, s in zip(parsed, data)]
        bok = [_matches(p, s) for p, s in zip(base, data)]
        row["exact"] = sum(all(m.values()) for m in ok)
        row["baseline_exact"] = sum(all(m.values()) for m in bok)
        for s in SLOTS:
            row[f"ok_{s}"] = sum(m[s] for m in ok)
            row[f"baseline_ok_{s}"] = sum(m[s] for m in bok)
        families: dict[str, list[int]] = {}
        for x, m in zip(data, ok):
            counts = families.setdefault(x.family, [0, 0])
            counts[0] += all(m.values())
            counts[1] += 1
        row["family_exact"] = json.dumps(families)  # family -> [exact, n]
        fails = [(x.text, x.family, {k: getattr(p, k) for k in SLOTS if not m[k]}) for x, p, m in zip(data, parsed, ok)
                 if not all(m.values())]
        row["failures"] = json.dumps(fails[:5])
        return row

    def _timing(self, case: dict, ctx: Context) -> dict:
        parser = _parser(ctx)
        texts = [s.text for s in _subsample(_splits(ctx)["random"], case["n"], case["seed"] + 7)]
        call_parser(parser, texts[0])  # warm-up
        times = []
        for t in texts:
            t0 = time.perf_counter()
            call_parser(parser, t)
            times.append((time.perf_counter() - t0) * 1000.0)
        return {"kind": "timing", "n": len(texts), "parse_ms": statistics.median(times),
                "parse_p90_ms": float(np.percentile(times, 90))}

    def _speech(self, case: dict, ctx: Context) -> dict:
        import jiwer

        from evaluation.speech_synth import engine_identity, synthesize
        from hri.verbal import cache
        from hri.verbal.dataset import tokenize

        asr, parser = _recognizer(ctx), _parser(ctx)
        samples = _utterances(_splits(ctx), case["seed"], case["n"])
        refs = [" ".join(tokenize(s.text)) for s in samples]
        utterances = [[s.text, case["voice"], case["speed"], case["noise_db"], case["seed"] + i]
                      for i, s in enumerate(samples)]

        def transcribe() -> list[str]:
            return [call_recognizer(asr, *synthesize(text, voice, speed, noise, seed=seed))
                    for text, voice, speed, noise, seed in utterances]

        identity = getattr(asr, "cache_identity", None)  # a plugin recogniser without one is not cached
        hyps = transcribe() if not isinstance(identity, str) else cache.cached("verbal-transcripts", {
            "recognizer": identity, "synthesizer": ctx.memo(("synthesizer",), engine_identity),
            "utterances": utterances}, transcribe)
        out = jiwer.process_words(refs, [h if h else "<empty>" for h in hyps])
        parsed = modules.parse_all(parser, hyps)
        from_text = modules.parse_all(parser, refs)
        return {"kind": "speech", "voice": case["voice"], "speed": case["speed"],
                "noise": "clean" if case["noise_db"] is None else f"{case['noise_db']}db",
                "n": len(samples), "ref_words": sum(len(r.split()) for r in refs),
                "substitutions": out.substitutions, "deletions": out.deletions, "insertions": out.insertions,
                "exact": sum(all(_matches(p, s).values()) for p, s in zip(parsed, samples)),
                "exact_from_text": sum(all(_matches(p, s).values()) for p, s in zip(from_text, samples)),
                "sentence_exact": sum(r == h for r, h in zip(refs, hyps)),
                "examples": json.dumps([[r, h] for r, h in zip(refs, hyps)][:3])}

    def summarize(self, rows: list[dict], options: SuiteOptions) -> dict:
        text = [r for r in rows if r["kind"] == "text"]
        summary: dict = {"exact_match": {}, "per_slot": {}, "per_slot_by_split": {}, "per_family": {},
                         "baseline": {"exact_match": {}, "per_slot": {}}, "n": {}}
        for sp in SPLITS:
            rs = [r for r in text if r["split"] == sp]
            n = sum(r["n"] for r in rs)
            summary["n"][sp] = n
            summary["exact_match"][sp] = sum(r["exact"] for r in rs) / n
            summary["baseline"]["exact_match"][sp] = sum(r["baseline_exact"] for r in rs) / n
            summary["per_slot_by_split"][sp] = {s: sum(r[f"ok_{s}"] for r in rs) / n for s in SLOTS}
            if sp == "heldout_templates":
                counts: dict[str, list[int]] = {}
                for r in rs:
                    for fam, (k, m) in json.loads(r["family_exact"]).items():
                        c = counts.setdefault(fam, [0, 0])
                        c[0], c[1] = c[0] + k, c[1] + m
                summary["per_family"] = {fam: k / m for fam, (k, m) in sorted(counts.items())}
        n_all = sum(r["n"] for r in text)
        for s in SLOTS:
            summary["per_slot"][s] = sum(r[f"ok_{s}"] for r in text) / n_all
            summary["baseline"]["per_slot"][s] = sum(r[f"baseline_ok_{s}"] for r in text) / n_all
        timing = [r for r in rows if r["kind"] == "timing"]
        summary["parse_ms"] = timing[0]["parse_ms"] if timing else None
        speech = [r for r in rows if r["kind"] == "speech"]
        if speech:
            def agg(rs):
                errors = sum(r["substitutions"] + r["deletions"] + r["insertions"] for r in rs)
                n = sum(r["n"] for r in rs)
                return {"wer": errors / sum(r["ref_words"] for r in rs), "exact_match": sum(r["exact"] for r in rs) / n,
                        "exact_match_from_text": sum(r["exact_from_text"] for r in rs) / n,
                        "sentence_exact": sum(r["sentence_exact"] for r in rs) / n, "n_utterances": n}
            summary["speech"] = agg(speech)
            for key in ("noise", "voice", "speed"):
                values = sorted({r[key] for r in speech}, key=str)
                summary["speech"][f"by_{key}"] = {str(v): agg([r for r in speech if r[key] == v]) for v in values}
        summary["modules"] = {"parser": modules.name(options, "parser"), "speech": modules.name(options, "speech")}
        return summary

    def report(self, rows: list[dict], summary: dict, out_dir: Path) -> str:
        pct = lambda v: "n/a" if v is None else f"{100 * v:.2f}%"  # noqa: E731
        chosen = summary.get("modules", {}).get("parser", "bilstm")
        who = "Bi-LSTM" if chosen == "bilstm" else f"`{chosen}`"
        about = ("Shipped Bi-LSTM checkpoint" if chosen == "bilstm" else f"Command parser `{chosen}` (`hri list`)")
        lines = ["## Verbal commands (paper Section 4.2, Figures 18-20, Table 3)", "",
                 f"{about} on regenerated test sets the shipped checkpoint never trained on "
                 f"({summary['n']['random']} random-split commands of the trained template families, "
                 f"{summary['n']['heldout_templates']} commands of held-out families), against the keyword/rule baseline. "
                 f"{_checkpoint_note() if chosen == 'bilstm' else ''}", "",
                 "| parser | exact match random | exact match held-out families |", "|---|---|---|",
                 f"| {who} | {pct(summary['exact_match']['random'])} | {pct(summary['exact_match']['heldout_templates'])} |",
                 f"| rule baseline | {pct(summary['baseline']['exact_match']['random'])} | "
                 f"{pct(summary['baseline']['exact_match']['heldout_templates'])} |", "",
                 f"| slot | {who} random | {who} held-out | baseline (both) |", "|---|---|---|---|"]
        for s in SLOTS:
            lines.append(f"| {s} | {pct(summary['per_slot_by_split']['random'][s])} | "
                         f"{pct(summary['per_slot_by_split']['heldout_templates'][s])} | {pct(summary['baseline']['per_slot'][s])} |")
        if summary["per_family"]:
            lines += ["", f"| held-out family | {who} exact match |", "|---|---|"]
            lines += [f"| {fam} | {pct(v)} |" for fam, v in summary["per_family"].items()]
        if summary.get("parse_ms") is not None:
            lines += ["", f"Parse time: median **{summary['parse_ms']:.2f} ms** per command (one at a time, CPU)."]
        fails = [f for r in rows if r["kind"] == "text" for f in json.loads(r["failures"])][:6]
        if fails:
            lines += ["", "Some failures (text, family, wrong slots as predicted):", ""]
            lines += [f"- `{t}` ({fam}): {wrong}" for t, fam, wrong in fails]
        sp = summary.get("speech")
        if sp:
            recognizer = summary.get("modules", {}).get("speech", "pocketsphinx")
            lines += ["", f"### Speech (espeak-ng -> {recognizer}"
                      + (" with the command trigram model" if recognizer == "pocketsphinx" else "") + " -> parser)", "",
                      f"Overall over {sp['n_utterances']} utterances: WER **{pct(sp['wer'])}**, end-to-end all-slot exact "
                      f"match **{pct(sp['exact_match'])}** (parsing the true text of the same commands: "
                      f"{pct(sp['exact_match_from_text'])}; transcript identical to the text: {pct(sp['sentence_exact'])}).", "",
                      "| condition | utterances | WER | end-to-end exact match |", "|---|---|---|---|"]
            for key in ("noise", "voice", "speed"):
                for v, m in sp[f"by_{key}"].items():
                    lines.append(f"| {key} {v} | {m['n_utterances']} | {pct(m['wer'])} | {pct(m['exact_match'])} |")
            ex = [e for r in rows if r["kind"] == "speech" for e in json.loads(r["examples"])][:6]
            lines += ["", "Examples (reference -> transcript):", ""] + [f"- `{a}` -> `{b}`" for a, b in ex]
        if (COMPARISON_DIR / "comparison.json").exists():
            from hri.verbal.compare import comparison_markdown

            comparison = json.loads((COMPARISON_DIR / "comparison.json").read_text())
            lines += ["", "### Architecture comparison (Table 3, Figure 20; committed output of `hri verbal compare`)", "",
                      comparison_markdown(comparison)]
            png = COMPARISON_DIR / "comparison.png"
            if png.exists():
                out_dir.mkdir(parents=True, exist_ok=True)
                shutil.copy(png, out_dir / "verbal_comparison.png")
                lines += ["![Figure 20 style curves](verbal_comparison.png)"]
        return "\n".join(lines) + "\n"


SUITE = VerbalSuite()
