#!/usr/bin/env python3
"""hillsim against OpenSim 4.6 at matched accuracy (issue 5, part 3).

    python3 tools/bench-opensim.py --hillsim target/release/hillsim --native BENCH_BIN \
        [--out target/bench/opensim.json] [--quick]

For each reference case in tests/data/opensim/sims/ (isometric and suspended; damped, undamped,
rigid tendon) this

1. builds the OpenSim model in Python as its JSON describes it (Millard2012EquilibriumMuscle,
   F0 20 N, l_opt 0.2 m, l_ts 0.1 m, ...; isometric: insertion welded at l_MT 0.3 m; suspended:
   a 2 kg body on a vertical slider under g = 9.81 from the static equilibrium in the JSON),
   checks it by integrating on the 0.5 ms grid at accuracy 1e-6 and comparing tendon force with
   the tight (1e-10) reference CSV (it should reproduce the JSON's
   `max_abs_diff_acc1e-6_vs_1e-10`), and times `Manager.integrate(0.5)` at accuracy 1e-6;
2. picks our tolerance: the largest on a grid (10^(-k/4)) whose max |ΔF_T| against the same
   tight CSV is no larger than OpenSim's own error at 1e-6 (from the JSON);
   and a second one, like for like: OpenSim's JSON error comes from its grid run, which restarts
   the integrator every 0.5 ms (1000 stops), far more accurate than the single `integrate(0.5)`
   that is timed. So the error of the timed run itself is measured too (at the states it
   computes, against OpenSim at accuracy 1e-10 stopped at those same times), and the largest
   tolerance whose grid error is no larger than that is timed as well;
3. times our run at that tolerance natively (the criterion bench binary's timing mode) and in
   wasm (tools/bench-wasm-repeat.mjs, `benchRepeat`), both with the 0.5 ms output grid (1001
   rows) and integration only (output_dt = t_end);
OpenSim, native and wasm rounds alternate, so all three see the same machine load.
If `import opensim` fails, the OpenSim figures come from the timings recorded in the sims JSON
(marked "recorded") and the report says so.
"""

import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SIMS = ROOT / "tests" / "data" / "opensim" / "sims"
CASES = [
    "isometric_elastic_damp0p1",
    "isometric_elastic_damp0",
    "isometric_rigid_damp0p1",
    "isometric_rigid_damp0",
    "suspended_m2kg_elastic_damp0p1",
    "suspended_m2kg_elastic_damp0",
    "suspended_m2kg_rigid_damp0p1",
    "suspended_m2kg_rigid_damp0",
]
TOLERANCES = [10 ** (-k / 4) for k in range(20, 49)]  # 1e-5 ... 1e-12
# the like-for-like search, against the timed run's (larger) error
WIDE_TOLERANCES = [10 ** (-k / 4) for k in range(12, 49)]  # 1e-3 ... 1e-12


def read_tight(case):
    with open(SIMS / f"{case}_tight.csv") as f:
        rows = list(csv.DictReader(f))
    return [float(r["time"]) for r in rows], [float(r["tendon_force"]) for r in rows]


# ---- OpenSim ---------------------------------------------------------------------------------
def opensim_available():
    try:
        import opensim

        # no opensim.log in the working tree, and no per-integrate() report (it would be timed)
        opensim.Logger.removeFileSink()
        opensim.Logger.setLevelString("error")
        return True
    except Exception as e:  # noqa: BLE001
        print(f"bench-opensim: `import opensim` failed ({e}); using the timings recorded in the sims JSON", file=sys.stderr)
        return False


def build_opensim(meta):
    import opensim as osim

    m = meta["muscle"]
    model = osim.Model()
    model.setName(meta["case"])
    model.setGravity(osim.Vec3(*meta["gravity"]))
    ground = model.getGround()
    inertia = osim.Inertia(*meta["body_inertia"])
    if meta["scenario"] == "isometric":
        body = osim.Body("block", 1.0, osim.Vec3(0), inertia)
        model.addBody(body)
        joint = osim.WeldJoint("weld", ground, osim.Vec3(0, -0.3, 0), osim.Vec3(0), body, osim.Vec3(0), osim.Vec3(0))
        model.addJoint(joint)
    else:
        body = osim.Body("mass", meta["mass_kg"], osim.Vec3(0), inertia)
        model.addBody(body)
        # a slider's axis is its frames' x axis: turn both frames +90° about z so it is ground +Y
        turn = osim.Vec3(0, 0, math.pi / 2)
        joint = osim.SliderJoint("slider", ground, osim.Vec3(0), turn, body, osim.Vec3(0), turn)
        joint.updCoordinate().setName("y")
        model.addJoint(joint)
    muscle = osim.Millard2012EquilibriumMuscle("muscle", m["max_isometric_force"], m["optimal_fiber_length"], m["tendon_slack_length"], m["pennation_angle_at_optimal"])
    muscle.addNewPathPoint("origin", ground, osim.Vec3(0))
    muscle.addNewPathPoint("insertion", body, osim.Vec3(0))
    muscle.set_max_contraction_velocity(m["max_contraction_velocity"])
    muscle.set_ignore_tendon_compliance(m["ignore_tendon_compliance"])
    muscle.set_ignore_activation_dynamics(m["ignore_activation_dynamics"])
    muscle.setFiberDamping(m["fiber_damping"])
    muscle.setActivationTimeConstant(m["activation_time_constant"])
    muscle.setDeactivationTimeConstant(m["deactivation_time_constant"])
    muscle.setMinimumActivation(m["minimum_activation"])
    muscle.setDefaultActivation(m["default_activation"])
    muscle.setDefaultFiberLength(m["default_fiber_length"])
    muscle.setMinControl(m["min_control"])
    muscle.setMaxControl(m["max_control"])
    model.addForce(muscle)
    controller = osim.PrescribedController()
    controller.setName("excitation")
    controller.addActuator(muscle)
    controller.prescribeControlForActuator("muscle", osim.Constant(1.0))
    model.addController(controller)
    state = model.initSystem()
    for path, value in meta["initial_state"].items():
        model.setStateVariableValue(state, path, value)
    model.realizeVelocity(state)
    return model, state


def opensim_time(model, state, accuracy, repeats):
    """Seconds of each Manager.integrate(0.5) from the initial state, and the steps of the last."""
    import opensim as osim

    times, steps = [], None
    for i in range(repeats + 1):
        s = osim.State(state)
        s.setTime(0.0)
        manager = osim.Manager(model)
        manager.setIntegratorAccuracy(accuracy)
        manager.initialize(s)
        t0 = time.perf_counter()
        manager.integrate(0.5)
        if i > 0:  # the first is a warm-up
            times.append(time.perf_counter() - t0)
        steps = manager.getStateStorage().getSize() - 1
    return times, steps


def opensim_grid_error(model, state, accuracy, ref_time, ref_force):
    """max |F_T − F_T,tight| of OpenSim itself on the 0.5 ms grid (repeated integrate(t))."""
    import opensim as osim

    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(s)
    muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get("muscle"))
    worst = 0.0
    for i, t in enumerate(ref_time):
        if i == 0:
            st = s
        else:
            st = manager.integrate(t)
        model.realizeDynamics(st)
        worst = max(worst, abs(muscle.getTendonForce(st) - ref_force[i]))
    return worst


def opensim_timed_run_error(model, state, accuracy):
    """max |F_T − F_T,tight| of the single `integrate(0.5)` at `accuracy` that is timed, at the
    states it computes, against OpenSim at accuracy 1e-10 stopped at those same times."""
    import opensim as osim

    muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get("muscle"))
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(s)
    manager.integrate(0.5)
    trajectory = osim.StatesTrajectory.createFromStatesTable(model, manager.getStatesTable())
    times, forces = [], []
    for i in range(trajectory.getSize()):
        st = trajectory.get(i)
        model.realizeDynamics(st)
        times.append(st.getTime())
        forces.append(muscle.getTendonForce(st))
    tight = osim.State(state)
    tight.setTime(0.0)
    reference = osim.Manager(model)
    reference.setIntegratorAccuracy(1e-10)
    reference.initialize(tight)
    worst, at = 0.0, 0.0
    for t, force in zip(times[1:], forces[1:]):
        st = reference.integrate(t)
        model.realizeDynamics(st)
        diff = abs(force - muscle.getTendonForce(st))
        if diff > worst:
            worst, at = diff, t
    return worst, at, len(times) - 1


# ---- hillsim -----------------------------------------------------------------------------------
def our_scenario(hillsim, case, tolerance, output_dt=None):
    preset = "millard-isometric" if case.startswith("isometric") else "millard-suspended"
    sets = [f"tolerance={tolerance!r}", f"rigid_tendon={'true' if 'rigid' in case else 'false'}", f"fiber_damping={0.0 if case.endswith('damp0') else 0.1}"]
    if preset == "millard-suspended":
        sets.append("mass=2")
    if output_dt is not None:
        sets.append(f"output_dt={output_dt!r}")
    cmd = [hillsim, "scenario", preset] + [x for s in sets for x in ("--set", s)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def our_error(hillsim, scenario, ref_time, ref_force):
    out = subprocess.run([hillsim, "run", "-", "--format", "json"], input=json.dumps(scenario), check=True, capture_output=True, text=True).stdout
    run = json.loads(out)
    force, t = run["columns"]["tendon_force"], run["columns"]["time"]
    if len(t) != len(ref_time) or max(abs(a - b) for a, b in zip(t, ref_time)) > 1e-9:
        raise SystemExit(f"bench-opensim: our output grid does not match the reference ({len(t)} vs {len(ref_time)} rows)")
    stats = run["summary"]["integrator_stats"]
    return max(abs(a - b) for a, b in zip(force, ref_force)), stats


def run_jobs(command, jobs, env=None):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump({"jobs": jobs}, f)
        spec = f.name
    try:
        if env is not None:
            out = subprocess.run(command, check=True, capture_output=True, text=True, env={**os.environ, **env, "HILLSIM_NATIVE_TIMING": spec}).stdout
        else:
            out = subprocess.run(command + [spec], check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(spec)
    return {r["label"]: r for r in (json.loads(line) for line in out.splitlines() if line.startswith("{"))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hillsim", default=str(ROOT / "target" / "release" / "hillsim"))
    ap.add_argument("--native", default=os.environ.get("HILLSIM_BENCH_BIN", ""))
    ap.add_argument("--pkg", default="www/pkg")
    ap.add_argument("--out", default=str(ROOT / "target" / "bench" / "opensim.json"))
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    alternations = 2 if a.quick else 5
    os_repeats = 5 if a.quick else 7

    have_opensim = opensim_available()
    result = {"opensim_available": have_opensim, "cases": {}, "alternations": alternations}
    if have_opensim:
        import opensim as osim

        result["opensim_version"] = osim.GetVersionAndDate()

    models = {}
    for case in CASES:
        meta = json.loads((SIMS / f"{case}.json").read_text())
        ref_time, ref_force = read_tight(case)
        target = meta["max_abs_diff_acc1e-6_vs_1e-10"]["tendon_force"]
        entry = {"opensim_error_recorded": target, "opensim_steps_recorded": meta["integrator"]["steps_single_call_integrate_0p5s"],
                 "opensim_recorded_median_s": meta["timing_integrate_0p5s"]["acc1e-6_default_manager"]["median_s"]}
        if have_opensim:
            model, state = build_opensim(meta)
            models[case] = (model, state)
            entry["opensim_error_in_session"] = opensim_grid_error(model, state, 1e-6, ref_time, ref_force)
            err, at, steps = opensim_timed_run_error(model, state, 1e-6)
            entry["opensim_timed_run_error"] = {"max_abs_dF_T": err, "at_s": at, "steps": steps}

        def search(tolerances, limit):
            """The largest tolerance with our grid error ≤ limit, and what was tried."""
            tried = []
            for tol in tolerances:
                err, stats = our_error(a.hillsim, our_scenario(a.hillsim, case, tol), ref_time, ref_force)
                tried.append({"tolerance": tol, "max_abs_dF_T": err, "steps": stats["accepted_steps"], "rhs": stats["rhs_evaluations"]})
                if err <= limit:
                    return tried[-1], tried
            return None, tried

        # the largest tolerance on the grid with our error ≤ OpenSim's at 1e-6
        entry["matched"], entry["tolerance_search"] = search(TOLERANCES, target)
        chosen = entry["matched"]
        if "opensim_timed_run_error" in entry:
            entry["like_for_like"], entry["like_for_like_search"] = search(WIDE_TOLERANCES, entry["opensim_timed_run_error"]["max_abs_dF_T"])
        print(f"{case}: OpenSim error {target:.2e} N (in session {entry.get('opensim_error_in_session', float('nan')):.2e}); ours ≤ that at tolerance {chosen and chosen['tolerance']:.2e}: {chosen and chosen['max_abs_dF_T']:.2e} N, {chosen and chosen['steps']} steps", flush=True)
        if entry.get("like_for_like"):
            l4l, timed = entry["like_for_like"], entry["opensim_timed_run_error"]
            print(f"{case}: OpenSim's timed run: error {timed['max_abs_dF_T']:.2e} N at t = {timed['at_s']:.4f} s ({timed['steps']} steps); ours ≤ that at tolerance {l4l['tolerance']:.2e}: {l4l['max_abs_dF_T']:.2e} N, {l4l['steps']} steps", flush=True)
        result["cases"][case] = entry

    # timing, alternating OpenSim / native / wasm
    def jobs(calls_scale):
        out = []
        for case, entry in result["cases"].items():
            if not entry["matched"]:
                continue
            tol = entry["matched"]["tolerance"]
            variants = [("grid", tol, None), ("integration_only", tol, 0.5)]
            if entry.get("like_for_like"):
                variants.append(("like_for_like", entry["like_for_like"]["tolerance"], 0.5))
            for variant, tolerance, output_dt in variants:
                out.append({"label": f"{case}|{variant}", "kind": "repeat", "scenario": our_scenario(a.hillsim, case, tolerance, output_dt), "repeats": calls_scale, "rounds": 3})
        return out

    job_list = jobs(60 if a.quick else 150)
    samples = {case: {"opensim": [], "native_grid": [], "native_integration_only": [], "native_like_for_like": [], "wasm_grid": [], "wasm_integration_only": [], "wasm_like_for_like": []} for case in result["cases"]}
    os_steps = {}
    for _ in range(alternations):
        if have_opensim:
            for case, (model, state) in models.items():
                times, steps = opensim_time(model, state, 1e-6, os_repeats)
                samples[case]["opensim"] += times
                os_steps[case] = steps
        if a.native and Path(a.native).exists():
            for label, r in run_jobs([a.native], job_list, env={}).items():
                case, variant = label.split("|")
                samples[case][f"native_{variant}"] += r["all_s"]
        wasm = run_jobs(["node", str(ROOT / "tools" / "bench-wasm-repeat.mjs"), "--pkg", a.pkg], job_list)
        for label, r in wasm.items():
            case, variant = label.split("|")
            samples[case][f"wasm_{variant}"] += r["all_s"]

    for case, entry in result["cases"].items():
        s = samples[case]
        med = {k: (statistics.median(v) if v else None) for k, v in s.items()}
        entry["samples"] = s
        entry["median_s"] = med
        entry["opensim_steps_in_session"] = os_steps.get(case)
        os_t = med["opensim"] if med["opensim"] is not None else entry["opensim_recorded_median_s"]
        entry["opensim_timing_source"] = "in session" if med["opensim"] is not None else "recorded in sims JSON"
        for k in ("native_grid", "native_integration_only", "native_like_for_like", "wasm_grid", "wasm_integration_only", "wasm_like_for_like"):
            entry[f"speedup_{k}"] = (os_t / med[k]) if med[k] else None
        fmt = lambda x: f"{x * 1e6:8.1f} µs" if x is not None else "     n/a"
        print(f"{case:32} OpenSim {fmt(os_t)} ({entry['opensim_timing_source']}); native {fmt(med['native_integration_only'])} / grid {fmt(med['native_grid'])}; wasm {fmt(med['wasm_integration_only'])} / grid {fmt(med['wasm_grid'])};"
              f" speed-up native {entry['speedup_native_integration_only'] or 0:.0f}× (grid {entry['speedup_native_grid'] or 0:.0f}×), wasm {entry['speedup_wasm_integration_only'] or 0:.0f}× (grid {entry['speedup_wasm_grid'] or 0:.0f}×);"
              f" like for like native {entry['speedup_native_like_for_like'] or 0:.0f}×, wasm {entry['speedup_wasm_like_for_like'] or 0:.0f}×", flush=True)

    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=1))
    print(f"wrote {os.path.relpath(a.out, ROOT)}")


if __name__ == "__main__":
    main()
