"""uavmpc from Python: model predictive control of small fixed-wing UAVs (docs/python.md).

    import uavmpc
    fig4 = uavmpc.run("configs/paper_fig4.yaml")             # the closed loop, as `uavmpc run`
    fig4["y_p"], fig4.summary["outputs"]                       # numpy columns, the summary as a dict
    ctl = uavmpc.Stepper("configs/paper_fig4.yaml", {"controller.move_weight": 2})
    u = ctl.step(y)                                            # u(t_k) for your own plant loop

Scenarios are files, YAML text or dicts (``Scenario``), with ``--set``-style overrides: a dict
``{"key.path": value}`` or a list of ``"key.path=value"``. Errors are Python exceptions carrying
the command line's message: ``ScenarioError`` (a ValueError; ``.location`` is file:line:col,
``.key`` the key path), ``ValueError`` for wrong arguments, ``NumericalError`` (an
ArithmeticError).
"""
import json as _json
import os as _os

from . import _uavmpc
from ._uavmpc import NumericalError, ScenarioError, StepStatus

__all__ = ["Scenario", "Stepper", "RunResult", "run", "analyze", "margins", "poles", "design_report",
           "ScenarioError", "NumericalError", "StepStatus", "__version__"]
__version__ = _uavmpc.version()


def _overrides(overrides):
    """A dict {key.path: value} (values as JSON, which YAML reads) or an iterable of 'k=v'."""
    if overrides is None:
        return []
    if isinstance(overrides, str):
        return [overrides]
    if isinstance(overrides, dict):
        return [f"{k}={v if isinstance(v, str) else _json.dumps(v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]


class Scenario:
    """A validated scenario: ``Scenario(path_or_dict, overrides)``, or the class methods."""

    def __init__(self, source, overrides=None):
        if isinstance(source, Scenario):
            self._s = _uavmpc.load(source._s.text, source._s.source, source._s.overrides + _overrides(overrides))
        elif isinstance(source, dict):
            self._s = _uavmpc.load(_json.dumps(source), "<dict>", _overrides(overrides))
        elif isinstance(source, (str, _os.PathLike)):
            path = _os.fspath(source)
            self._s = _uavmpc.load(_uavmpc.read_text(path), path, _overrides(overrides))
        else:
            raise TypeError(f"a scenario is a path, a dict or a Scenario, not {type(source).__name__}")

    @classmethod
    def from_file(cls, path, overrides=None):
        return cls(path, overrides)

    @classmethod
    def from_dict(cls, d, overrides=None):
        return cls(dict(d), overrides)

    @classmethod
    def from_yaml(cls, text, name="<yaml>", overrides=None):
        self = cls.__new__(cls)
        self._s = _uavmpc.load(text, name, _overrides(overrides))
        return self

    def with_overrides(self, overrides):
        """The same scenario with more overrides (checked like the file)."""
        return Scenario(self, overrides)

    name = property(lambda self: self._s.name)
    description = property(lambda self: self._s.description)
    source = property(lambda self: self._s.source)
    sample_time = property(lambda self: self._s.sample_time)
    duration = property(lambda self: self._s.duration)
    input_names = property(lambda self: self._s.input_names)
    output_names = property(lambda self: self._s.output_names)
    state_names = property(lambda self: self._s.state_names)

    def effective_yaml(self):
        """The scenario with every default filled in (`uavmpc run --print-config`)."""
        return self._s.effective_yaml()

    def __repr__(self):
        return f"uavmpc.Scenario({self.name!r} from {self.source!r})"


def _scenario(source, overrides):
    if isinstance(source, Scenario) and not overrides:
        return source
    return Scenario(source, overrides)


class RunResult:
    """The trace of a run (``columns``, ``data`` rows × columns, ``result["y_p"]``) and its summary."""

    def __init__(self, columns, data, summary_json, warnings, diverged, message):
        self.columns = list(columns)
        self.data = data
        self.summary = _json.loads(summary_json) if summary_json else None
        self.warnings = list(warnings)
        self.diverged = bool(diverged)
        self.message = message
        self._index = {c: i for i, c in enumerate(self.columns)}

    def __getitem__(self, column):
        try:
            return self.data[:, self._index[column]]
        except KeyError:
            raise KeyError(f"the trace has no column {column!r}; it has {', '.join(self.columns)}") from None

    def __contains__(self, column):
        return column in self._index

    def keys(self):
        return list(self.columns)

    @property
    def t(self):
        return self["t"]

    def to_dataframe(self):
        """The trace as a pandas DataFrame (needs pandas)."""
        import pandas
        return pandas.DataFrame(self.data, columns=self.columns)

    def __repr__(self):
        return f"uavmpc.RunResult({self.data.shape[0]} samples x {len(self.columns)} columns" + \
               (", diverged)" if self.diverged else ")")


def run(scenario, overrides=None, summary=True):
    """Simulates the closed loop (`uavmpc run`): a RunResult. summary=False skips the summary."""
    return RunResult(*_uavmpc.run(_scenario(scenario, overrides)._s, summary))


def analyze(scenario, overrides=None, loop_matrices=False):
    """`uavmpc analyze --json` as a dict: time-domain indices, loop margins, closed-loop modes."""
    return _json.loads(_uavmpc.analyze(_scenario(scenario, overrides)._s, loop_matrices))


def margins(scenario, overrides=None):
    """The margins of every loop broken at a plant input (a list of dicts, from analyze())."""
    return analyze(scenario, overrides)["linear"].get("loops", [])


def poles(scenario, overrides=None):
    """The closed-loop poles (z-plane) of the unconstrained loop as a complex numpy array."""
    import numpy
    lin = analyze(scenario, overrides)["linear"]
    return numpy.array([complex(p["z_real"], p["z_imag"]) for p in lin.get("closed_loop_poles", [])])


def design_report(scenario, overrides=None):
    """`uavmpc info --json` as a dict: gains, horizons, eigenvalues, warnings."""
    return _json.loads(_uavmpc.design_report(_scenario(scenario, overrides)._s))


class Stepper(_uavmpc.Stepper):
    """The scenario's controller and estimator, designed once, stepped by your loop:
    ``u = ctl.step(y, r=None, d=None, x=None)`` (r: ny × columns preview, None: the scenario's).
    Exactly the per-sample path of `uavmpc run` (docs/api.md)."""

    def __init__(self, scenario, overrides=None):
        super().__init__(_scenario(scenario, overrides)._s)

    def design_report(self):
        return _json.loads(self.design_report_json())

    def __repr__(self):
        return f"uavmpc.Stepper({self.name!r}, next sample {self.next_index})"
