"""The Python package uavmpc (issue 17 items 3 and 5; docs/python.md), run by ctest with
PYTHONPATH=build/python. Independent checks: the command-line tool's own CSV and JSON, a closed
loop written here in numpy, and the bad inputs of item 5."""
import csv
import json
import math
import os
import re
import subprocess

import numpy as np
import pytest

import uavmpc

SRC = os.environ.get("UAVMPC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.environ.get("UAVMPC_TOOL", os.path.join(SRC, "build", "uavmpc"))
FIG4 = os.path.join(SRC, "configs", "paper_fig4.yaml")


def config(name):
    return os.path.join(SRC, "configs", name + ".yaml")


def tool_run(tmp_path, scenario, *args):
    """`uavmpc run` of the command line: its trace as {column: array} and its summary."""
    out, summary = tmp_path / "trace.csv", tmp_path / "summary.json"
    subprocess.run([TOOL, "run", scenario, "-o", str(out), "--summary", str(summary), *args], check=True)
    with open(out) as f:
        rows = list(csv.reader(f))
    data = np.array(rows[1:], dtype=float)
    return {c: data[:, i] for i, c in enumerate(rows[0])}, json.loads(summary.read_text())


def expm(M):
    """exp(M) by scaling and squaring of the Taylor series (independent of uavmpc's Padé)."""
    s = max(0, int(math.ceil(math.log2(max(np.abs(M).sum(axis=1).max(), 1e-300)))) + 1)
    A = M / 2.0 ** s
    E, term = np.eye(len(M)), np.eye(len(M))
    for k in range(1, 30):
        term = term @ A / k
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def test_version():
    assert re.match(r"0\.\d+\.\d+ \(", uavmpc.__version__)


def test_run_equals_the_command_line(tmp_path):
    fig4 = uavmpc.run(FIG4)
    trace, summary = tool_run(tmp_path, FIG4)
    assert fig4.columns == list(trace)
    assert fig4.data.shape == (61, len(trace))
    for c in fig4.columns:
        np.testing.assert_array_equal(fig4[c], trace[c])  # the CSV holds the shortest exact text
    assert fig4.summary["outputs"] == summary["outputs"]
    assert fig4.summary["scenario"]["hash_fnv1a64"] == summary["scenario"]["hash_fnv1a64"]
    assert not fig4.diverged
    assert abs(fig4["y_p"][-1] - 5.0) < 0.01
    assert fig4.t[1] == 0.1 and "u_delta_a" in fig4 and "nope" not in fig4
    with pytest.raises(KeyError, match="no column 'nope'"):
        fig4["nope"]


def test_dataframe():
    df = uavmpc.run(FIG4).to_dataframe()
    assert list(df.columns)[:4] == ["t", "r_p", "y_p", "u_delta_a"]
    assert len(df) == 61 and df["y_p"].iloc[-1] == pytest.approx(5.0, abs=0.01)


def test_overrides_as_dict_or_list_equal_set(tmp_path):
    trace, _ = tool_run(tmp_path, FIG4, "--set", "controller.move_weight=10")
    for overrides in ({"controller.move_weight": 10}, ["controller.move_weight=10"], "controller.move_weight=10"):
        np.testing.assert_array_equal(uavmpc.run(FIG4, overrides)["u_delta_a"], trace["u_delta_a"])
    s = uavmpc.Scenario(FIG4).with_overrides({"simulation.duration": 2})
    assert s.duration == 2 and len(uavmpc.run(s).t) == 21


def test_scenario_from_dict_and_yaml():
    d = {
        "name": "fig4_dict",
        "plant": {"transfer_function": {"numerator": [1.1965], "denominator": [0.0502, 1]},
                  "inputs": [{"name": "delta_a", "unit": "deg"}], "outputs": [{"name": "p", "unit": "deg/s"}]},
        "references": {"p": {"type": "step", "time": 0, "value": 5}},
        "simulation": {"duration": 6, "sample_time": 0.1},
        "controller": {"type": "dmc", "model_horizon": 60, "prediction_horizon": 50, "control_horizon": 5,
                       "output_weight": 1, "move_weight": 1},
    }
    s = uavmpc.Scenario.from_dict(d)
    assert s.name == "fig4_dict" and s.input_names == ["delta_a"] and s.output_names == ["p"]
    np.testing.assert_array_equal(uavmpc.run(s)["u_delta_a"], uavmpc.run(FIG4)["u_delta_a"])
    y = uavmpc.Scenario.from_yaml(open(FIG4).read(), "fig4.yaml")
    assert y.name == "paper_fig4" and "prediction_horizon: 50" in y.effective_yaml()


def test_stepper_own_loop_reproduces_the_run():
    """A numpy closed loop around Stepper.step: the plant's exact ZOH from its (A, B, C, D)."""
    ctl = uavmpc.Stepper(FIG4)
    p = ctl.plant()
    n, m, nu = p["A"].shape[0], p["B"].shape[1], p["num_control_inputs"]
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = p["A"] * ctl.sample_time, p["B"] * ctl.sample_time
    E = expm(M)
    Phi, Gamma = E[:n, :n], E[:n, n:]
    x, w = p["initial_state"].copy(), np.zeros(m)
    w[:nu] = p["initial_input"]
    run = uavmpc.run(FIG4)
    us, ys = [], []
    for k in range(ctl.num_samples):
        t = k * ctl.sample_time
        w[nu:] = ctl.disturbance_inputs(t)
        y = p["C"] @ x + p["D"] @ w
        u = ctl.step(y, ctl.reference_preview(), ctl.measured_disturbances(t))
        assert ctl.last_step["index"] == k and ctl.last_step["status"] == uavmpc.StepStatus.UNCONSTRAINED
        us.append(u[0])
        ys.append(y[0])
        w[:nu] = u
        x = Phi @ x + Gamma @ w
    np.testing.assert_allclose(ys, run["y_p"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(us, run["u_delta_a"], rtol=0, atol=1e-12)


def test_plant_of_a_fanned_out_transfer_matrix_names_its_channels():
    """Wood-Berry: reflux fans out into channels at 1 and 7 min beside steam's at 3 min."""
    p = uavmpc.Stepper(config("wood_berry_dmc")).plant()
    assert p["num_control_inputs"] == 3 and p["B"].shape[1] == 3
    assert list(p["input_sources"]) == [0, 1, 0]
    assert list(p["input_delays"]) == [1.0, 3.0, 7.0]
    assert len(p["initial_input"]) == 2
    assert list(uavmpc.Stepper(FIG4).plant()["input_sources"]) == []


def test_stepper_replays_a_noisy_kalman_run_bit_for_bit():
    """MPC + Kalman filter + sensor noise: the run's measurements ym_<y> give its inputs exactly."""
    name = config("trainer60_bank_mpc")
    run = uavmpc.run(name)
    ctl = uavmpc.Stepper(name)
    assert ctl.has_estimator and not ctl.needs_plant_state
    for k in range(len(run.t)):
        y = np.array([run["ym_" + o][k] for o in ctl.output_names])
        u = ctl.step(y)  # r=None: the scenario's own reference preview
        for i, name_u in enumerate(ctl.input_names):
            assert u[i] == run["u_" + name_u][k]
    assert ctl.estimate.shape == (ctl.num_states,)


def test_stepper_preview_shapes_and_reset():
    ctl = uavmpc.Stepper(FIG4)
    u0 = ctl.step(0.0, 5.0)[0]  # scalars for one output: y, and r held over the horizon
    ctl.reset()
    assert ctl.next_index == 0
    assert ctl.step(np.zeros(1), np.full((1, 51), 5.0))[0] == u0
    ctl.reset()
    assert ctl.step([0], [5.0] * 51)[0] == u0  # lists, and a 1-D preview
    ctl.reset()
    assert ctl.step(np.zeros(1, dtype=np.int64), np.full((1, 3), 5, dtype=np.int32))[0] == u0  # safe casts
    assert ctl.design_report()["controller"]["type"] == "dmc"
    assert ctl.preview_length == 50 and ctl.num_inputs == 1 and ctl.name == "paper_fig4"


def test_analysis_dicts_equal_the_command_line():
    out = subprocess.run([TOOL, "analyze", FIG4, "--json"], check=True, capture_output=True, text=True).stdout
    cli = json.loads(out)
    py = uavmpc.analyze(FIG4)
    assert py["linear"]["loops"] == cli["linear"]["loops"]
    assert py["time_domain"] == cli["time_domain"]
    loops = uavmpc.margins(FIG4)
    assert loops[0]["gain_margin"] == cli["linear"]["loops"][0]["gain_margin"]
    poles = uavmpc.poles(FIG4)
    assert poles.dtype == complex and len(poles) == len(cli["linear"]["closed_loop_poles"])
    assert np.all(np.abs(poles) < 1.0)
    info = json.loads(subprocess.run([TOOL, "info", FIG4, "--json"], check=True, capture_output=True,
                                     text=True).stdout)
    assert uavmpc.design_report(FIG4) == info


def test_scenario_errors_carry_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ncontroler: {}\n")
    with pytest.raises(uavmpc.ScenarioError) as e:
        uavmpc.run(str(bad))
    assert str(e.value).startswith(f"{bad}:2:1: controler")
    assert e.value.location.startswith(f"{bad}:2:1") and e.value.key == "controler"
    cli = subprocess.run([TOOL, "run", str(bad), "-o", str(tmp_path / "o.csv")], capture_output=True, text=True)
    assert cli.returncode == 2 and str(e.value) in cli.stderr
    assert isinstance(e.value, ValueError)
    with pytest.raises(uavmpc.ScenarioError, match="controller.move_weight"):
        uavmpc.Stepper(FIG4, {"controller.move_weight": -1})
    with pytest.raises(uavmpc.ScenarioError, match="cannot open"):
        uavmpc.Scenario("/nonexistent/x.yaml")
    with pytest.raises(uavmpc.ScenarioError, match="mission"):
        uavmpc.Stepper(config("mission_route_l1"))
    with pytest.raises(TypeError):
        uavmpc.Scenario(42)


def test_bad_step_arguments_are_exceptions_not_crashes():
    ctl = uavmpc.Stepper(FIG4)
    r = ctl.reference_preview()
    with pytest.raises(ValueError, match="measurement y.*2 entries"):
        ctl.step(np.zeros(2), r)
    with pytest.raises(ValueError, match="1-D"):
        ctl.step(np.zeros((1, 1)), r)
    with pytest.raises(ValueError, match="reference preview is 2 x 51"):
        ctl.step(np.zeros(1), np.zeros((2, 51)))
    with pytest.raises(ValueError, match="not finite: p is nan"):
        ctl.step(np.array([np.nan]), r)
    with pytest.raises(ValueError, match="reference preview is not finite"):
        ctl.step(np.zeros(1), np.full((1, 51), np.inf))
    with pytest.raises(ValueError, match="measured disturbance"):
        ctl.step(np.zeros(1), r, d=np.zeros(3))
    with pytest.raises(TypeError):
        ctl.step(np.array(["a"]), r)  # a string array: no safe cast to float64
    with pytest.raises(TypeError):
        ctl.step(np.array([1j]), r)  # complex: no safe cast either
    with pytest.raises((TypeError, ValueError)):  # None: an object array numpy reads as nan
        ctl.step(None)
    with pytest.raises(ValueError):
        ctl.set_applied_input_map(5, 1.0, 0.0)
    assert ctl.next_index == 0  # no rejected call took a step
    lqr = uavmpc.Stepper(config("trainer60_bank_lqr"))
    with pytest.raises(ValueError, match="plant state"):
        lqr.step(np.zeros(lqr.num_outputs))
    assert lqr.step(np.zeros(lqr.num_outputs), x=np.zeros(lqr.num_states)).shape == (lqr.num_inputs,)

    class NoInit(uavmpc.Stepper):  # a step before the design: the constructor never ran
        def __init__(self):
            pass
    with pytest.raises(TypeError):
        NoInit()


def test_the_documented_example_runs(tmp_path, monkeypatch):
    """docs/python.md's notebook example, as written (matplotlib only if it is installed)."""
    text = open(os.path.join(SRC, "docs", "python.md")).read()
    code = re.search(r"<!-- example -->\n```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(SRC)
    env = {"__name__": "example", "OUTPUT_DIR": str(tmp_path)}
    exec(compile(code, "docs/python.md", "exec"), env)
    assert env["fig4"].data.shape[0] == 61
