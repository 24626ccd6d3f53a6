"""The Python bindings' costs (issue 17 item 4; docs/performance.md, "The stepping API and Python"):
Stepper.step per call over whole closed loops (float64 arrays prepared once), and uavmpc.run of
paper_fig4. Never run as a test. From the top of the repository:
    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_python.py
"""
import time, numpy as np, uavmpc, statistics
FIG4 = "configs/paper_fig4.yaml"
for name in ["paper_fig4", "paper_fig4_constrained", "trainer60_bank_mpc_full_state"]:
    ctl = uavmpc.Stepper(f"configs/{name}.yaml")
    r = ctl.reference_preview()
    y = np.zeros(ctl.num_outputs)
    x = np.zeros(ctl.num_states) if ctl.needs_plant_state else None
    K = ctl.num_samples
    best = []
    for rep in range(7):
        n = 0; tot = 0.0
        for outer in range(200 if K < 100 else 20):
            ctl.reset()
            t0 = time.perf_counter()
            if x is None:
                for k in range(K): ctl.step(y, r)
            else:
                for k in range(K): ctl.step(y, r, x=x)
            tot += time.perf_counter() - t0; n += K
        best.append(tot / n * 1e6)
    print(f"{name}: python step {statistics.median(best):.3f} us/step (median of 7)")
s = uavmpc.Scenario(FIG4)
for label, f in [("run(path)", lambda: uavmpc.run(FIG4)), ("run(Scenario)", lambda: uavmpc.run(s)),
                 ("run(Scenario, summary=False)", lambda: uavmpc.run(s, summary=False))]:
    ts = []
    for rep in range(7):
        t0 = time.perf_counter()
        for i in range(200): f()
        ts.append((time.perf_counter() - t0) / 200 * 1e3)
    print(f"{label}: {statistics.median(ts):.3f} ms (median of 7 x 200)")
