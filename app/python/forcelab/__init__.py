"""forcelab from Python: scenarios, runs, sweeps and the arm's model.

A thin layer over the C++ entry points the command line uses (the scenario parser and its
``--set`` overrides, the headless run, the metrics, the sweep runner, the arm model, the strategy
registry), so a run from Python gives the CLI's ``log.csv`` values exactly.

    >>> import forcelab
    >>> run = forcelab.run("default.yaml", set={"controller.type": "proportional"})
    >>> run.log["TrueForc[2]"][-1]          # numpy, float32 as log.csv has it
    >>> run.metrics["z"]["steady_error"]   # the metrics of forcelab compare

Relative scenario paths are looked up as given, then in forcelab's asset folder and its
``scenarios/`` folder (``asset_dir()``), so the shipped ones work by name. Long runs and sweeps
release the GIL and stop on Ctrl-C with ``KeyboardInterrupt`` (nothing is kept or written).
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from functools import cached_property
from typing import Any, Union

from . import _forcelab as _core
from ._forcelab import Model, __version__

__all__ = [
    "Model",
    "Run",
    "Scenario",
    "ScenarioError",
    "asset_dir",
    "load_scenario",
    "run",
    "strategies",
    "sweep",
    "test",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]
Overrides = Mapping[str, Any]

# An installed package carries its own copy of the assets; the build tree's module uses the
# source tree's (compiled in).
_PACKAGE_ASSETS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "assets")
if os.path.isdir(_PACKAGE_ASSETS):
    _core._set_asset_dir(_PACKAGE_ASSETS)


def asset_dir() -> str:
    """forcelab's asset folder: arms/, scenarios/, sweeps/ (relative paths are looked up there)."""
    return _core.asset_dir()


class ScenarioError(ValueError):
    """An invalid input: a scenario, an override, a sweep spec or the arm it names.

    ``str(e)`` is the command line's one-line message (what ``forcelab --headless`` prints after
    ``forcelab: `` before it exits 2): ``FILE:LINE: key 'KEY': found X; allowed Y``. Its parts are
    attributes, None where the message has none: ``file`` (the scenario or spec), ``line``
    (1-based), ``key`` (dotted), ``found``, ``allowed``, and ``override`` (the ``KEY=VALUE`` an
    error of an override is about; the message then starts ``--set KEY=VALUE:``, as the CLI's).
    """

    def __init__(
        self,
        message: str,
        file: str | None = None,
        override: str | None = None,
        line: int | None = None,
        key: str | None = None,
        found: str | None = None,
        allowed: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.override = override
        self.line = line
        self.key = key
        self.found = found
        self.allowed = allowed


_core._set_scenario_error(ScenarioError)


# ---- overrides: Python values as the YAML text --set takes ----


def _yaml(value: Any) -> str:
    """A Python value as YAML text (what follows '=' in --set KEY=VALUE)."""
    if hasattr(value, "tolist"):
        value = value.tolist()  # numpy scalars and arrays: Python numbers and lists
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)  # shortest round-trip: the parser reads the same double back
    if isinstance(value, str):
        return value
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_yaml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    raise TypeError(f"override value {value!r}: allowed numbers, bool, str, lists, dicts or None")


def _sets(overrides: Overrides | None) -> list[str]:
    return [f"{k}={_yaml(v)}" for k, v in (overrides or {}).items()]


# ---- scenarios ----

_KEY = re.compile(r"([^.\[\]]+)((?:\[\d+\])*)")


def _lookup(values: Any, key: str) -> Any:
    """The value at a dotted key with list indices ("controller.gains.Kv[2]", "events[0].t")."""
    node = values
    walked = ""
    for part in key.split("."):
        m = _KEY.fullmatch(part)
        if m is None:
            raise KeyError(f"{key}: found '{part}'; allowed NAME or NAME[INDEX]")
        name = m.group(1)
        if not isinstance(node, Mapping) or name not in node:
            allowed = ", ".join(node) if isinstance(node, Mapping) else "nothing (a value)"
            raise KeyError(f"{key}: found no '{name}' in {walked or 'the scenario'}; "
                           f"allowed {allowed}")
        node = node[name]
        walked = f"{walked}.{name}" if walked else name
        for idx in re.findall(r"\[(\d+)\]", m.group(2)):
            i = int(idx)
            if not isinstance(node, list) or i >= len(node):
                n = len(node) if isinstance(node, list) else 0
                raise KeyError(f"{key}: found index {i} into {walked} ({n} values)")
            node = node[i]
            walked += f"[{i}]"
    return node


def _leaves(values: Mapping[str, Any], prefix: str = "") -> Iterator[str]:
    for k, v in values.items():
        key = f"{prefix}.{k}" if prefix else k
        if isinstance(v, Mapping):
            yield from _leaves(v, key)
        elif isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v):
            for i, x in enumerate(v):
                yield from _leaves(x, f"{key}[{i}]")
        else:
            yield key


class _Section(Mapping[str, Any]):
    """A part of a scenario (sc.controller, sc.controller.gains): keys as attributes or items."""

    def __init__(self, values: Mapping[str, Any], path: str) -> None:
        self._values = values
        self._path = path

    def __getitem__(self, key: str) -> Any:
        return _wrap(_lookup(self._values, key), f"{self._path}.{key}")

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(str(e)) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __dir__(self) -> list[str]:
        return list(self._values)

    def __repr__(self) -> str:
        return f"<{self._path}: {dict(self._values)!r}>"


def _wrap(value: Any, path: str) -> Any:
    if isinstance(value, Mapping):
        return _Section(value, path)
    return copy.deepcopy(value)


class Scenario:
    """A parsed, validated scenario (``load_scenario``), immutable.

    Every key reads as an attribute or by its dotted name, as the README's key table and
    ``--set`` name it: ``sc.surface.stiffness``, ``sc["controller.gains.Kfi"]``,
    ``sc["arm.q0[2]"]``, ``sc["events[0].t"]``. Values are what the parser made of the file and
    its overrides (defaults filled in); ``controller.gains`` holds every gain of the strategy with
    the value a run starts with. Per-joint lists the file leaves out are empty (the key's default
    rule applies, README "Scenario files"). ``with_()`` makes a modified copy.
    """

    def __init__(self, handle: _core.ScenarioHandle) -> None:
        self._handle = handle
        self._values: dict[str, Any] = handle.values()

    @property
    def path(self) -> str:
        """The scenario file, resolved."""
        return self._handle.path

    @property
    def text(self) -> str:
        """The file's text as it was read at load (modified copies parse this text again)."""
        return self._handle.text

    @property
    def overrides(self) -> list[str]:
        """The overrides applied, as ``KEY=VALUE`` (--set) strings, in order."""
        return list(self._handle.overrides)

    @property
    def keep_events(self) -> bool:
        """With a controller.type override: whether the events keep the original law's gains."""
        return self._handle.keep_events

    @property
    def notices(self) -> list[str]:
        """What the URDF loader chose for this arm, one line each."""
        return list(self._handle.notices)

    def __getitem__(self, key: str) -> Any:
        return _wrap(_lookup(self._values, key), key)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(str(e)) from None

    def __contains__(self, key: str) -> bool:
        try:
            _lookup(self._values, key)
        except KeyError:
            return False
        return True

    def get(self, key: str, default: Any = None) -> Any:
        """The value at a dotted key, or ``default`` when the scenario has no such key."""
        return self[key] if key in self else default

    def keys(self) -> list[str]:
        """Every leaf key, dotted (``surface.stiffness``, ``input[0].axes``...)."""
        return list(_leaves(self._values))

    def to_dict(self) -> dict[str, Any]:
        """The whole scenario as nested dicts and lists (a copy)."""
        return copy.deepcopy(self._values)

    def with_(
        self,
        overrides: Overrides | None = None,
        /,
        *,
        keep_events: bool | None = None,
        **more: Any,
    ) -> Scenario:
        """A copy with more overrides, applied after this one's through the --set machinery.

        ``sc.with_({"controller.type": "impedance", "surface.stiffness": 1e5})`` or
        ``sc.with_(seed=3)``. Values are Python numbers, bools, strings (YAML text), lists, dicts
        or None (null). Raises ScenarioError as ``--set`` would.
        """
        sets = _sets(overrides) + _sets(more)
        ke = self.keep_events if keep_events is None else keep_events
        return Scenario(self._handle.with_overrides(sets, ke))

    def __repr__(self) -> str:
        extra = f" with {', '.join(self.overrides)}" if self.overrides else ""
        return f"<forcelab.Scenario {self.path}{extra}>"


def load_scenario(
    path: PathLike, set: Overrides | None = None, keep_events: bool = False
) -> Scenario:
    """Parses and validates a scenario file, as ``forcelab --scenario PATH --set K=V`` does.

    ``set``: overrides, ``{"controller.gains.Kv[2]": 150, "controller.type": "impedance"}``,
    applied as --set applies them (so one is validated like the file). ``keep_events``: with a
    controller.type override, keep the events' gains of the original strategy (--keep-events).
    Raises ScenarioError with the command line's one-line message.
    """
    return Scenario(_core.load_scenario(os.fspath(path), _sets(set), keep_events))


# ---- runs ----


class Run:
    """A finished headless run (``forcelab.run``): its log, summary and metrics.

    ``log``: every column of log.csv, by log.csv's names, as read-only numpy arrays.
      - ``t`` (float64, s) and every numeric signal (float32: RefForc, MezForc, Filter_Forc,
        Fdot, MezXVel, MezP, TrueForc, Tau, RefP; bool: contact) are views on the run's own
        log ring, strided by its row size: no second copy of the log. The Run (or any array
        taken from it) keeps the ring alive.
      - float32 is what the log record holds; log.csv prints each value in its shortest
        round-trip form, so ``numpy.float32(cell) == run.log[col][i]`` exactly, and
        ``numpy.format_float_positional(x)`` gives the same digits (t: float64, the same with
        ``float``).
      - ``SHybrid[i]`` (uint8 0/1: one bit of a byte in the ring), ``controller``, ``safety``
        and ``event`` (object arrays of str, "" where log.csv's cell is empty) are made from the
        rows when ``log`` is first read (about 30 bytes a row; the ring holds 240).
    ``summary``: summary.json's dict. ``metrics``: the run's entry in ``forcelab compare``'s
    compare.json: ``safety_stop``, ``controllers``, ``duration`` and one dict per force axis
    (``metrics["z"]["overshoot"]``; None where a metric has no value).
    """

    def __init__(self, data: _core.RunData, scenario: Scenario) -> None:
        self._data = data
        self.scenario: Scenario = scenario
        """The scenario that ran (with its overrides)."""

    @cached_property
    def log(self) -> dict[str, Any]:
        """Every log.csv column by name, in log.csv's order (see the class docstring)."""
        columns: dict[str, Any] = self._data.columns()
        return columns

    @cached_property
    def summary(self) -> dict[str, Any]:
        """summary.json's dict (the run's wall time is this run's)."""
        summary: dict[str, Any] = json.loads(self._data.summary_json)
        return summary

    @cached_property
    def metrics(self) -> dict[str, Any]:
        """The metrics module's numbers: compare.json's entry for this run."""
        metrics: dict[str, Any] = json.loads(self._data.metrics_json)["run"]
        return metrics

    @property
    def expectations(self) -> list[dict[str, Any]]:
        """The scenario's ``expect:`` entries judged on this run, in the file's order (summary.json's
        ``expectations``; [] for a scenario without any): each ``line`` (in the scenario file),
        ``text`` (the entry as written), ``state`` ("pass", "fail" or "pending"), ``pass`` (bool),
        ``measured`` (the value measured, None where there is none), ``measured_text`` (the value
        in words, "9.98 N") and ``why`` where the value alone does not say what failed."""
        expectations: list[dict[str, Any]] = self.summary.get("expectations", [])
        return expectations

    @property
    def passed(self) -> bool:
        """Every expectation met, and no safety stop but one an expectation asks for (the CLI's
        exit status 0; True for a scenario without expectations and without a stop)."""
        return bool(self._data.passed)

    @property
    def rows(self) -> int:
        """Rows of the log (control cycles run)."""
        return self._data.rows

    @property
    def notices(self) -> list[str]:
        """What forcelab chose for the user on this arm (the CLI's "note:" lines)."""
        return list(self._data.notices)

    def to_pandas(self) -> Any:
        """The log as a pandas DataFrame (columns as in log.csv; needs python3-pandas).

        The DataFrame holds its own copy of the numbers (pandas copies columns into its blocks).
        """
        import pandas  # type: ignore[import]  # optional (python3-pandas), without type stubs

        return pandas.DataFrame(self.log)

    def write(self, out_dir: PathLike) -> None:
        """Writes out_dir/log.csv and out_dir/summary.json as ``--headless --out`` does (the same
        writer: log.csv is the CLI's byte for byte; summary.json's timings are this run's)."""
        self._data.write(os.fspath(out_dir))

    def __repr__(self) -> str:
        return (f"<forcelab.Run {self.summary['controller']} {self.rows} rows, "
                f"safety_stop {self.summary['safety_stop']}>")


def run(
    scenario: PathLike | Scenario, set: Overrides | None = None, keep_events: bool | None = None
) -> Run:
    """Runs a scenario headless, as fast as the machine allows, and returns the Run.

    ``scenario``: a path (as ``load_scenario`` takes it) or a Scenario. ``set`` and
    ``keep_events`` as for ``load_scenario`` (with a Scenario: ``set`` applies after its own
    overrides; ``keep_events`` None keeps its own). The same
    scenario, overrides and seed give exactly the values of ``forcelab --headless``'s log.csv.
    The scenario's ``expect:`` block is judged on the run (``Run.expectations``); ``set={"expect":
    ""}`` drops it, as ``--no-expect`` does (a shorter ``duration`` may need that: a window past
    the run's end is an error). The run releases the GIL (runs in several Python threads go in
    parallel) and Ctrl-C stops it within a few milliseconds with KeyboardInterrupt. Raises
    ScenarioError for invalid input.
    """
    if isinstance(scenario, Scenario):
        changed = set or (keep_events is not None and keep_events != scenario.keep_events)
        sc = scenario.with_(set, keep_events=keep_events) if changed else scenario
    else:
        sc = load_scenario(scenario, set=set, keep_events=bool(keep_events))
    return Run(_core.run(sc._handle), sc)


# ---- sweeps ----


def sweep(
    spec: PathLike,
    jobs: int = 0,
    progress: Callable[[dict[str, Any]], None] | None = None,
    set: Overrides | None = None,
    progress_period: float = 0.5,
) -> list[dict[str, Any]]:
    """Runs a sweep spec (README "Sweeps") as ``forcelab sweep SPEC --jobs N`` does.

    Returns results.csv's rows as dicts keyed by its header (every axis key as the spec writes
    it, ``seed``, ``class``, ``safety_stop``, ``AXIS.METRIC``..., ``reason``); numbers as floats
    (6 significant digits, as results.csv), None for an empty cell. ``pandas.DataFrame(rows)``
    equals ``pandas.read_csv("results.csv")``. ``jobs``: worker threads (0: every core), which run
    with the GIL released. ``progress(p)`` is called on this thread about every
    ``progress_period`` s with ``{"done", "total", "elapsed_s", "classes": {class: count}}``; an
    exception it raises stops the sweep. ``set``: overrides applied to every point before its
    axes. Ctrl-C stops the workers with KeyboardInterrupt. A relative spec path is also looked up
    in the asset folder's sweeps/.
    """
    if jobs < 0:
        raise ValueError(f"jobs: found {jobs}; allowed 0 (every core) or a number of threads")
    return _core.sweep(os.fspath(spec), _sets(set), jobs, progress, progress_period)


# ---- scenarios as tests ----


def test(
    paths: PathLike | Sequence[PathLike],
    jobs: int = 0,
    set: Overrides | None = None,
    keep_events: bool = False,
    filter: str | None = None,
    out: PathLike | None = None,
    keep_logs: bool = False,
) -> list[dict[str, Any]]:
    """Runs every scenario with an ``expect:`` block under ``paths`` as ``forcelab test`` does
    (README "Scenarios as tests"): the same file walk (folders recursively, sorted; YAML files
    without expectations skipped), the same run and judgement of each, on the sweep runner's
    ``jobs`` worker threads (0: every core) with the GIL released.

    Returns one dict per scenario, in the walk's order: ``path``, ``passed`` (bool: what
    ``forcelab test`` prints as PASS), ``wall_s``, ``message`` (the first failure's line, None when
    it passed), ``failures`` (every failed expectation as the CLI words it, a load error, an
    unexpected safety stop), ``expectations`` (summary.json's list, as ``Run.expectations``),
    ``summary_line`` (the headless run's stdout line) and ``kept`` (the folder its outputs went to,
    or None). ``set``, ``keep_events``, ``filter`` (a shell glob on the path or the file name),
    ``out`` and ``keep_logs`` are the CLI's ``--set``, ``--keep-events``, ``--filter``, ``--out``
    and ``--keep-logs``. A scenario that does not load is a failed result, not an exception.
    Raises FileNotFoundError for a path that does not exist, ValueError when no scenario with
    expectations is found, ScenarioError for a bad override; Ctrl-C stops every worker within
    about 10 ms with KeyboardInterrupt (no result, nothing half-written).
    """
    if jobs < 0:
        raise ValueError(f"jobs: found {jobs}; allowed 0 (every core) or a number of threads")
    if keep_logs and out is None:
        raise ValueError("keep_logs: needs out (the folder the outputs are kept in)")
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    results = _core.test([os.fspath(p) for p in paths], _sets(set), keep_events, jobs,
                         filter or "", os.fspath(out) if out is not None else "", keep_logs)
    for r in results:
        r["expectations"] = json.loads(r.pop("expectations_json"))
    return results


# ``from forcelab import test`` in a user's test file must not make pytest collect it as a test.
test.__test__ = False  # type: ignore[attr-defined]


# ---- strategies ----


def strategies() -> list[dict[str, Any]]:
    """Every strategy of the registry, in the paper's order: the table --list-controllers prints.

    Each: ``type`` (the scenario's controller.type), ``equation``, ``title``, ``law``, ``hybrid``,
    ``joint_space``, ``paper_routine`` and ``paper_us`` (Figure 3's routine and its time on the
    MC3200, None where the paper has none), and ``gains``: dicts with ``name``, ``unit``,
    ``rot_unit`` (None: as unit), ``shape`` (task: x y z rx ry rz; joint: per joint; scalar;
    vector), ``default`` (on a six-joint arm; per kg m^2 of each joint's effective inertia when
    ``default_per_joint_inertia``), ``default_from`` (a scenario key whose value is the default),
    ``min``, ``max`` (the accepted range), ``min_joints`` and ``doc``.
    """
    return _core.strategies()
