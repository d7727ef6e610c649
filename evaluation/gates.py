"""Accuracy gates: thresholds on dotted summary.json keys, read from a TOML file (gates.toml).

Use `load_gates(path)` to read a file and `check_gates(gates, summary, quick)` to check a summary;
`hri eval --gates FILE` does both after a run, `hri gates check FILE RUN_DIR` on a finished run.

Format, one table per gate (any other field is an error)::

    [[gate]]
    key = "rotation.sift.max_out_of_plane_deg.yaw"   # dotted summary.json key; first part = suite
    op = ">="                                          # one of >=, <=, >, <, ==
    value = 45                                         # a finite number
    quick = false      # true: also checked on --quick runs (default false)
    name = "..."       # optional, unique in the file; defaults to "<key> <op> <value>"

A gate cannot switch itself off: it is skipped only when its suite (the key's first part) did not
run, or when it is a full-run gate (quick = false) on a --quick run. If its suite ran but the key is
absent (a typo, a renamed summary key), the gate fails, naming the closest existing keys. A value
that is not a finite number (NaN, null, a table) fails too. Two gates with the same label, an
unknown field or op, or a value that is not a number make the whole file invalid (InputError).
"""

from __future__ import annotations

import difflib
import math
import operator
import tomllib
from dataclasses import dataclass
from pathlib import Path

from hri.errors import InputError

OPS = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt, "==": operator.eq}
FIELDS = ("key", "op", "value", "quick", "name")
# Sections of summary.json that describe the run, not a suite's results.
META_SECTIONS = ("run", "gates")
_MISSING = object()


@dataclass(frozen=True)
class Gate:
    """One threshold on a summary key."""

    key: str
    op: str
    value: float
    quick: bool = False
    name: str = ""

    @property
    def label(self) -> str:
        return self.name or f"{self.key} {self.op} {self.value:g}"

    @property
    def suite(self) -> str:
        return self.key.split(".", 1)[0]


@dataclass(frozen=True)
class GateOutcome:
    """A gate checked against one summary: status is "passed", "failed" or "skipped"."""

    gate: Gate
    status: str
    actual: object = None
    reason: str = ""


def load_gates(path: Path) -> list[Gate]:
    """Parse a gates TOML file strictly; raises InputError (one line naming the file and the gate)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path}: gates file not found") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a folder, not a gates file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read gates file: {err}") from None
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"{path}: malformed TOML: {err}") from None
    unknown = set(data) - {"gate"}
    if unknown:
        raise InputError(f"{path}: unknown top-level key(s) {sorted(unknown)}; expected [[gate]] tables")
    entries = data.get("gate", [])
    if not isinstance(entries, list):
        raise InputError(f"{path}: 'gate' must be an array of tables ([[gate]])")
    gates: list[Gate] = []
    seen: dict[str, int] = {}
    for i, entry in enumerate(entries):
        where = f"{path}: gate #{i + 1}"
        if not isinstance(entry, dict):
            raise InputError(f"{where}: expected a [[gate]] table")
        if isinstance(entry.get("name"), str) and entry["name"]:
            where += f" ({entry['name']!r})"
        elif isinstance(entry.get("key"), str):
            where += f" ({entry['key']})"
        extra = set(entry) - set(FIELDS)
        if extra:
            raise InputError(f"{where}: unknown key(s) {sorted(extra)}; a gate's fields are {', '.join(FIELDS)}")
        for required in ("key", "op", "value"):
            if required not in entry:
                raise InputError(f"{where}: missing field '{required}'")
        key, op, value = entry["key"], entry["op"], entry["value"]
        if not isinstance(key, str) or not key.strip() or any(not p for p in key.split(".")):
            raise InputError(f"{where}: 'key' must be a non-empty dotted string, got {key!r}")
        if op not in OPS:
            raise InputError(f"{where}: 'op' must be one of {', '.join(OPS)}, got {op!r}")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{where}: 'value' must be a number, got {value!r}")
        if not math.isfinite(value):
            raise InputError(f"{where}: 'value' must be a finite number, got {value!r}")
        quick = entry.get("quick", False)
        if not isinstance(quick, bool):
            raise InputError(f"{where}: 'quick' must be true or false, got {quick!r}")
        name = entry.get("name", "")
        if not isinstance(name, str):
            raise InputError(f"{where}: 'name' must be a string, got {name!r}")
        gate = Gate(key=key, op=op, value=float(value), quick=quick, name=name)
        if gate.label in seen:
            raise InputError(f"{where}: duplicate gate {gate.label!r} (also gate #{seen[gate.label]}); "
                             "give one of them another name")
        seen[gate.label] = i + 1
        gates.append(gate)
    return gates


def lookup(summary: dict, dotted: str):
    """summary["a"]["b"]["c"] for "a.b.c"; returns the module's _MISSING sentinel when absent.

    A summary key may itself contain dots (e.g. the distance "1.22" in
    "pointing.mediapipe.1.22.accuracy"): at each level the longest matching key wins.
    """
    parts = dotted.split(".")

    def descend(node, i: int):
        if i == len(parts):
            return node
        if not isinstance(node, dict):
            return _MISSING
        for j in range(len(parts), i, -1):
            key = ".".join(parts[i:j])
            if key in node:
                found = descend(node[key], j)
                if found is not _MISSING:
                    return found
        return _MISSING

    return descend(summary, 0)


def leaf_keys(node, prefix: str = "") -> list[str]:
    """Every dotted path to a non-table value under `node` (the keys a gate can name)."""
    if not isinstance(node, dict):
        return [prefix] if prefix else []
    out: list[str] = []
    for k, v in node.items():
        out += leaf_keys(v, f"{prefix}.{k}" if prefix else str(k))
    return out


def suites_run(summary: dict) -> set[str]:
    """Names of the suites a summary covers: its run.suites, else its non-meta top-level sections."""
    run = summary.get("run")
    if isinstance(run, dict) and isinstance(run.get("suites"), list):
        return {str(s) for s in run["suites"]}
    return {k for k in summary if k not in META_SECTIONS}


def check_gates(gates: list[Gate], summary: dict, quick: bool) -> list[GateOutcome]:
    """Check every gate against a summary; quick runs check only gates with quick = true.

    Skipped: the gate's suite did not run, or a full-run gate on a quick run. Failed: the suite ran
    but the key is missing (the reason names the closest keys), the value is not a finite number,
    or the comparison is false.
    """
    ran = suites_run(summary)
    outcomes = []
    for gate in gates:
        if gate.suite not in ran:
            outcomes.append(GateOutcome(gate, "skipped", reason=f"suite {gate.suite} did not run"))
            continue
        if quick and not gate.quick:
            outcomes.append(GateOutcome(gate, "skipped", reason="not a quick gate"))
            continue
        actual = lookup(summary, gate.key)
        if actual is _MISSING:
            outcomes.append(GateOutcome(gate, "failed", reason=_missing_reason(gate, summary)))
        elif isinstance(actual, bool) or not isinstance(actual, (int, float)) or not math.isfinite(actual):
            outcomes.append(GateOutcome(gate, "failed", actual, reason="; ".join(
                filter(None, ("not a finite number", worst_name(gate.key, summary))))))
        elif OPS[gate.op](actual, gate.value):
            outcomes.append(GateOutcome(gate, "passed", actual))
        else:
            outcomes.append(GateOutcome(gate, "failed", actual, reason="; ".join(
                filter(None, (worst_name(gate.key, summary), interval_note(gate, summary))))))
    return outcomes


def worst_name(key: str, summary: dict) -> str:
    """For a gate on a worst group or object (`<suite>.worst_group.<m>`, `...worst_object...`): "worst
    group: <name>" from the summary's `worst_group_name` / `worst_object_name` twin key; else ""."""
    for part, kind in (("worst_group", "group"), ("worst_object", "object")):
        if f".{part}." in f".{key}.":
            name = lookup(summary, f".{key}.".replace(f".{part}.", f".{part}_name.", 1).strip("."))
            return "" if name is _MISSING else f"worst {kind}: {name}"
    return ""


def interval_note(gate: Gate, summary: dict) -> str:
    """For a failed gate on a worst group (`<suite>.worst_group.<m>`): that group's 95 % interval from
    the summary's `<suite>.group_interval.<group>.<m>` = [lo, hi, n] (`evaluation.group_figures`) and
    whether it still reaches the required value, i.e. whether the group is shown to miss the goal or
    has too few samples to tell; "" for any other gate or when the summary has no interval."""
    if ".worst_group." not in f".{gate.key}.":
        return ""
    suite, metric = gate.key.split(".worst_group.", 1)
    name = lookup(summary, f"{suite}.worst_group_name.{metric}")
    interval = _MISSING if name is _MISSING else lookup(summary, f"{suite}.group_interval.{name}.{metric}")
    if not isinstance(interval, list) or len(interval) != 3:
        return ""
    lo, hi, n = interval
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in (lo, hi)):
        return ""
    reaches = OPS[gate.op](hi, gate.value) or OPS[gate.op](lo, gate.value)
    verdict = ("reaches the goal: too few samples to show this group misses it" if reaches
               else "lies wholly outside the goal: this group misses it")
    return f"95 % interval [{lo:.3g}, {hi:.3g}] ({n} samples) {verdict}"


def _missing_reason(gate: Gate, summary: dict) -> str:
    keys = leaf_keys(summary.get(gate.suite), gate.suite)
    close = difflib.get_close_matches(gate.key, keys, n=3, cutoff=0.6)
    hint = f"; closest: {', '.join(close)}" if close else (f"; suite {gate.suite} has no keys" if not keys else "")
    return f"key missing from summary though suite {gate.suite} ran{hint}"


def format_failure(outcome: GateOutcome) -> str:
    """One line: the failing gate, its value and threshold."""
    g = outcome.gate
    why = f" ({outcome.reason})" if outcome.reason else ""
    value = "missing" if outcome.actual is None and outcome.reason.startswith("key missing") else repr(outcome.actual)
    return f"FAILED {g.label}: {g.key} = {value}, required {g.op} {g.value:g}{why}"
