#!/usr/bin/env python3
"""OpenSim 4.6 reference traces for muscles read from real model files (tests/osim.rs).

    python3 -m venv /tmp/osim2 && /tmp/osim2/bin/pip install opensim==4.6 numpy
    /tmp/osim2/bin/python tools/opensim-osim/make_references.py [--quick] [--only CASE ...]

Writes tests/data/opensim/osim/<case>_<system>.csv and .json, and properties.json (every muscle
of both files as OpenSim reports it once the model is loaded). Reads only
tests/data/osim/*.osim. Made with OpenSim 4.6 from PyPI (`opensim` 4.6, version string
4.6-2026-06-22-85aaf64); a full run takes about a minute. `--quick` runs at accuracy 1e-6 and
prints only (writes nothing).

Each case: OpenSim loads the real model file (the 3.x Rajagopal model is upgraded by OpenSim
itself), the muscle is cloned with every property it has (curves included), and the clone's
path is replaced by two points, so that it sits in a stand-alone model of its own:

- isometric: both path points in ground, (0, 0, 0) and (L, 0, 0), L = l_opt·cos φ_opt + l_ts
  (hillsim's default system for a muscle read from a file);
- suspended: origin in ground at (0, 0, 0), insertion at the origin of a body 'mass' on a
  SliderJoint along ground +Y (joint frames turned by π/2 about z), gravity (0, -9.81, 0),
  l_MT = -y. The mass is 90 % of what the fully active muscle holds at its optimal length,
  m = 0.9·F0·cos φ_opt / g (rounded to 4 significant digits). It starts at rest at static
  equilibrium: y such that, with the fiber equilibrated (equilibrateMuscles), the tendon force
  is m·g, found by bisection on y from the shortest path up (the first such y, as hillsim
  takes it).

Where a file lacks a setting a case needs, it is set on the clone and the case says so
(`overrides`): fiber damping 0 (both files have 0.1 throughout) and a rigid tendon for a
gait2392 muscle (none is rigid there). The activation starts at the muscle's own default
activation (the file's, or OpenSim's default 0.05 where the file gives none), with the fiber
equilibrated at it; the excitation is 1 from t = 0 (PrescribedController, Constant(1.0)).

As for tests/data/opensim/sims/: the Manager's default integrator (RungeKuttaMerson) at
accuracy 1e-10, stopped on every point of the 0.5 ms grid with repeated Manager.integrate(t)
(1001 rows for 0.5 s). A second run at accuracy 1e-8 gives an estimate of the reference's own
error (max |Δ| per column, in the JSON).
"""

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import opensim as osim

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "tests" / "data" / "osim"
OUT = ROOT / "tests" / "data" / "opensim" / "osim"
DT = 0.0005
T_END = 0.5
ACCURACY = 1e-10
CHECK_ACCURACY = 1e-8
GRAVITY = 9.81
BODY_INERTIA = 1e-4

FILES = {"rajagopal": "Rajagopal2015.osim", "gait2392": "gait2392_millard2012muscle.osim"}

# chosen to cover pennated and parallel fibers, short and long tendons, rigid and elastic
# tendons, and fiber damping 0.1 and 0 (see README.md there for the table)
CASES = [
    {"case": "rajagopal_soleus_r", "file": "rajagopal", "muscle": "soleus_r", "overrides": {},
     "note": "pennated (0.381 rad), long elastic tendon (l_ts = 6.3 l_opt), damping 0.1 as in the file"},
    {"case": "rajagopal_tibant_r_undamped", "file": "rajagopal", "muscle": "tibant_r", "overrides": {"fiber_damping": 0.0},
     "note": "pennated (0.195 rad), long elastic tendon (3.5 l_opt); fiber damping set to 0 on the clone (the file has 0.1)"},
    {"case": "rajagopal_glmax1_r", "file": "rajagopal", "muscle": "glmax1_r", "overrides": {},
     "note": "pennated (0.354 rad), short tendon (0.33 l_opt), rigid tendon as in the file, damping 0.1"},
    {"case": "rajagopal_glmin2_r_undamped", "file": "rajagopal", "muscle": "glmin2_r", "overrides": {"fiber_damping": 0.0},
     "note": "parallel fibers, short tendon (0.47 l_opt), rigid tendon as in the file; fiber damping set to 0 on the clone"},
    {"case": "gait2392_bifemlh_r", "file": "gait2392", "muscle": "bifemlh_r", "overrides": {},
     "note": "parallel fibers, long elastic tendon (3.0 l_opt), damping 0.1 (OpenSim's default: the file gives none)"},
    {"case": "gait2392_med_gas_r_undamped", "file": "gait2392", "muscle": "med_gas_r", "overrides": {"fiber_damping": 0.0},
     "note": "pennated (0.297 rad), long elastic tendon (6.5 l_opt); fiber damping set to 0 on the clone"},
    {"case": "gait2392_add_brev_r_rigid", "file": "gait2392", "muscle": "add_brev_r", "overrides": {"ignore_tendon_compliance": True},
     "note": "parallel fibers, short tendon (0.15 l_opt); rigid tendon set on the clone (gait2392 has none), damping 0.1"},
    {"case": "gait2392_glut_max2_r", "file": "gait2392", "muscle": "glut_max2_r", "overrides": {},
     "note": "parallel fibers, short elastic tendon (0.86 l_opt), damping 0.1"},
    {"case": "gait2392_glut_max2_r_no_activation_dynamics", "file": "gait2392", "muscle": "glut_max2_r",
     "overrides": {"ignore_activation_dynamics": True}, "excitation": {"ramp": [0.0, 0.1, 0.01, 1.0]},
     "note": "as gait2392_glut_max2_r with ignore_activation_dynamics set on the clone: the activation is the excitation, "
             "here a ramp from 0.01 to 1 over the first 0.1 s (PiecewiseLinearFunction (0, 0.01), (0.1, 1), (1, 1))"},
]

COLUMNS = ["time", "activation", "fiber_length", "tendon_length", "tendon_force", "fiber_force", "fiber_velocity",
           "pennation_angle", "musculotendon_length", "y", "vy"]
UNITS = {"time": "s", "activation": "1", "fiber_length": "m", "tendon_length": "m", "tendon_force": "N", "fiber_force": "N",
         "fiber_velocity": "m/s", "pennation_angle": "rad", "musculotendon_length": "m", "y": "m", "vy": "m/s"}

_keep = []  # OpenSim objects whose Python wrappers must outlive their models


def load_full(name):
    model = osim.Model(str(MODELS / FILES[name]))
    model.finalizeFromProperties()
    _keep.append(model)
    return model


def millard(model, name):
    force = model.getForceSet().get(name)
    return osim.Millard2012EquilibriumMuscle.safeDownCast(force)


def clone_muscle(full, name, overrides):
    original = millard(full, name)
    obj = original.clone()
    obj.thisown = False  # the stand-alone model owns it
    _keep.append(obj)
    m = osim.Millard2012EquilibriumMuscle.safeDownCast(obj)
    path = m.updGeometryPath()
    path.updPathPointSet().clearAndDestroy()
    path.updWrapSet().clearAndDestroy()
    if "fiber_damping" in overrides:
        m.setFiberDamping(overrides["fiber_damping"])
    if "ignore_tendon_compliance" in overrides:
        m.set_ignore_tendon_compliance(overrides["ignore_tendon_compliance"])
    if "ignore_activation_dynamics" in overrides:
        m.set_ignore_activation_dynamics(overrides["ignore_activation_dynamics"])
    return m


def excitation_function(case):
    """The excitation: 1 from t = 0, or a ramp (t0, t1, from, to) held at its ends."""
    ramp = case.get("excitation", {}).get("ramp")
    if ramp is None:
        return osim.Constant(1.0)
    t0, t1, u0, u1 = ramp
    f = osim.PiecewiseLinearFunction()
    f.addPoint(t0, u0)
    f.addPoint(t1, u1)
    f.addPoint(T_END + 1.0, u1)
    return f


def isometric_length(m):
    return m.getOptimalFiberLength() * math.cos(m.getPennationAngleAtOptimalFiberLength()) + m.getTendonSlackLength()


def hanging_mass(m):
    w = 0.9 * m.getMaxIsometricForce() * math.cos(m.getPennationAngleAtOptimalFiberLength())
    mass = w / GRAVITY
    digits = 4 - int(math.floor(math.log10(mass))) - 1
    return round(mass, digits)


def build(case, system, full):
    m = clone_muscle(full, case["muscle"], case["overrides"])
    model = osim.Model()
    model.setName(f"{case['case']}_{system}")
    ground = model.getGround()
    if system == "isometric":
        model.setGravity(osim.Vec3(0, 0, 0))
        m.addNewPathPoint("origin", ground, osim.Vec3(0, 0, 0))
        m.addNewPathPoint("insertion", ground, osim.Vec3(isometric_length(m), 0, 0))
        mass = None
    else:
        model.setGravity(osim.Vec3(0, -GRAVITY, 0))
        mass = hanging_mass(m)
        body = osim.Body("mass", mass, osim.Vec3(0), osim.Inertia(BODY_INERTIA, BODY_INERTIA, BODY_INERTIA))
        model.addBody(body)
        turn = osim.Vec3(0, 0, math.pi / 2)
        joint = osim.SliderJoint("slider", ground, osim.Vec3(0), turn, body, osim.Vec3(0), turn)
        coordinate = joint.updCoordinate()
        coordinate.setName("y")
        coordinate.setRangeMin(-10.0)
        coordinate.setRangeMax(10.0)
        model.addJoint(joint)
        m.addNewPathPoint("origin", ground, osim.Vec3(0, 0, 0))
        m.addNewPathPoint("insertion", body, osim.Vec3(0, 0, 0))
    model.addForce(m)
    controller = osim.PrescribedController()
    controller.setName("excitation")
    controller.addActuator(m)
    controller.prescribeControlForActuator(case["muscle"], excitation_function(case))
    model.addController(controller)
    state = model.initSystem()
    _keep.append(model)
    muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(case["muscle"]))
    coordinate = model.getCoordinateSet().get("y") if system == "suspended" else None
    if coordinate is not None:
        y0, steps = solve_hanging(model, state, muscle, coordinate, mass * GRAVITY)
        coordinate.setValue(state, y0)
        coordinate.setSpeedValue(state, 0.0)
    model.equilibrateMuscles(state)
    model.realizeAcceleration(state)
    return model, state, muscle, coordinate, mass


def tendon_force_at(model, state, muscle, coordinate, y):
    s = osim.State(state)
    coordinate.setValue(s, y)
    coordinate.setSpeedValue(s, 0.0)
    model.equilibrateMuscles(s)
    model.realizeDynamics(s)
    return muscle.getTendonForce(s)


def solve_hanging(model, state, muscle, coordinate, weight):
    """The first y (from the shortest path down) where the equilibrated tendon force is the weight."""
    shortest = muscle.getTendonSlackLength() + muscle.getMinimumFiberLengthAlongTendon() * 1.0001
    step = 0.002 * (muscle.getOptimalFiberLength() + muscle.getTendonSlackLength())
    low = shortest
    f_low = tendon_force_at(model, state, muscle, coordinate, -low)
    if f_low > weight:
        raise SystemExit(f"{muscle.getName()}: the shortest path already pulls more than the weight")
    high = low
    for _ in range(20000):
        high = low + step
        if tendon_force_at(model, state, muscle, coordinate, -high) >= weight:
            break
        low = high
    else:
        raise SystemExit(f"{muscle.getName()}: no length holds {weight} N")
    iterations = 0
    while high - low > 1e-15 * high and iterations < 200:
        mid = 0.5 * (low + high)
        if tendon_force_at(model, state, muscle, coordinate, -mid) < weight:
            low = mid
        else:
            high = mid
        iterations += 1
    return -0.5 * (low + high), iterations


def sample(model, st, muscle, coordinate):
    model.realizeDynamics(st)
    y = coordinate.getValue(st) if coordinate is not None else math.nan
    vy = coordinate.getSpeedValue(st) if coordinate is not None else math.nan
    return [st.getTime(), muscle.getActivation(st), muscle.getFiberLength(st), muscle.getTendonLength(st), muscle.getTendonForce(st),
            muscle.getFiberForce(st), muscle.getFiberVelocity(st), muscle.getPennationAngle(st), muscle.getLength(st), y, vy]


def run_grid(case, system, full, accuracy):
    model, state, muscle, coordinate, mass = build(case, system, full)
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(s)
    n = int(round(T_END / DT))
    rows = []
    for i in range(n + 1):
        st = s if i == 0 else manager.integrate(i / 2000.0)
        rows.append(sample(model, st, muscle, coordinate))
    return rows, model, state, muscle, coordinate, mass


# ---- what OpenSim reports ---------------------------------------------------------------------
def in_use(m):
    """The muscle's properties as the loaded model uses them (after the muscle's own changes)."""
    a, fv = m.getActiveForceLengthCurve(), m.getForceVelocityCurve()
    fp, t = m.getFiberForceLengthCurve(), m.getTendonForceLengthCurve()
    return {
        "max_isometric_force": m.getMaxIsometricForce(), "optimal_fiber_length": m.getOptimalFiberLength(),
        "tendon_slack_length": m.getTendonSlackLength(), "pennation_angle_at_optimal": m.getPennationAngleAtOptimalFiberLength(),
        "max_contraction_velocity": m.getMaxContractionVelocity(), "ignore_tendon_compliance": bool(m.get_ignore_tendon_compliance()),
        "ignore_activation_dynamics": bool(m.get_ignore_activation_dynamics()), "fiber_damping": m.getFiberDamping(),
        "default_activation": m.getDefaultActivation(), "activation_time_constant": m.getActivationTimeConstant(),
        "deactivation_time_constant": m.getDeactivationTimeConstant(), "minimum_activation": m.getMinimumActivation(),
        "maximum_pennation_angle": m.get_maximum_pennation_angle(), "min_control": m.getMinControl(),
        "minimum_fiber_length": m.getMinimumFiberLength(), "minimum_fiber_length_along_tendon": m.getMinimumFiberLengthAlongTendon(),
        "ActiveForceLengthCurve": {"min_norm_active_fiber_length": a.getMinActiveFiberLength(), "transition_norm_fiber_length": a.getTransitionFiberLength(),
                                   "max_norm_active_fiber_length": a.getMaxActiveFiberLength(), "shallow_ascending_slope": a.getShallowAscendingSlope(),
                                   "minimum_value": a.getMinValue()},
        "ForceVelocityCurve": {"concentric_slope_at_vmax": fv.getConcentricSlopeAtVmax(), "concentric_slope_near_vmax": fv.getConcentricSlopeNearVmax(),
                               "isometric_slope": fv.getIsometricSlope(), "eccentric_slope_at_vmax": fv.getEccentricSlopeAtVmax(),
                               "eccentric_slope_near_vmax": fv.getEccentricSlopeNearVmax(),
                               "max_eccentric_velocity_force_multiplier": fv.getMaxEccentricVelocityForceMultiplier(),
                               "concentric_curviness": fv.getConcentricCurviness(), "eccentric_curviness": fv.getEccentricCurviness()},
        "FiberForceLengthCurve": {"strain_at_zero_force": fp.getStrainAtZeroForce(), "strain_at_one_norm_force": fp.getStrainAtOneNormForce(),
                                  "stiffness_at_low_force_in_use": fp.getStiffnessAtLowForceInUse(),
                                  "stiffness_at_one_norm_force_in_use": fp.getStiffnessAtOneNormForceInUse(), "curviness_in_use": fp.getCurvinessInUse()},
        "TendonForceLengthCurve": {"strain_at_one_norm_force": t.getStrainAtOneNormForce(),
                                   "stiffness_at_one_norm_force_in_use": t.getStiffnessAtOneNormForceInUse(),
                                   "norm_force_at_toe_end_in_use": t.getNormForceAtToeEndInUse(), "curviness_in_use": t.getCurvinessInUse()},
    }


def all_properties():
    """Every Millard muscle of both files, as OpenSim 4.6 uses it once the model is set up."""
    out = {}
    for key, filename in FILES.items():
        model = osim.Model(str(MODELS / filename))
        model.initSystem()
        _keep.append(model)
        muscles = {}
        for i in range(model.getMuscles().getSize()):
            m = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get(i))
            if m is not None:
                muscles[m.getName()] = in_use(m)
        out[filename] = {"model_name": model.getName(), "muscles": muscles}
    return out


def make_case(case, system, full, quick):
    name = f"{case['case']}_{system}"
    t0 = time.perf_counter()
    acc = 1e-6 if quick else ACCURACY
    rows, model, state, muscle, coordinate, mass = run_grid(case, system, full, acc)
    lf0, ft0, lmt0 = rows[0][2], rows[0][4], rows[0][8]
    ft = [r[4] for r in rows]
    print(f"{name}: l_f(0) = {lf0:.9f} m ({lf0 / muscle.getOptimalFiberLength():.4f} l_opt), l_MT(0) = {lmt0:.9f} m, F_T(0) = {ft0:.6f} N, "
          f"F_T max {max(ft):.4f} N, F_T(end) {ft[-1]:.4f} N, l_f(end) {rows[-1][2] / muscle.getOptimalFiberLength():.4f} l_opt"
          + (f", mass {mass} kg, y(end) {rows[-1][9]:.6f} m" if mass else ""), flush=True)
    if quick:
        return
    rows_check, *_ = run_grid(case, system, full, CHECK_ACCURACY)
    diffs = {c: max(abs(a[i] - b[i]) for a, b in zip(rows, rows_check)) for i, c in enumerate(COLUMNS) if c != "time" and not math.isnan(rows[0][i])}
    print(f"{name}: acc 1e-8 vs 1e-10: max |ΔF_T| = {diffs['tendon_force']:.2e} N, |Δl_f| = {diffs['fiber_length']:.2e} m", flush=True)
    names = model.getStateVariableNames()
    initial_state = {names.get(i): model.getStateVariableValue(state, names.get(i)) for i in range(names.getSize())}
    columns = [c for i, c in enumerate(COLUMNS) if not math.isnan(rows[0][i])]
    keep = [i for i, c in enumerate(COLUMNS) if c in columns]
    meta = {
        "case": name,
        "muscle": case["muscle"],
        "file": FILES[case["file"]],
        "note": case["note"],
        "overrides": case["overrides"],
        "system": system,
        "opensim_version": osim.GetVersionAndDate(),
        "generated_by": "tools/opensim-osim/make_references.py",
        "muscle_in_use": in_use(muscle),
        "setup": ({"musculotendon_length": isometric_length(muscle), "path": "both points in ground: (0, 0, 0) and (L, 0, 0)"} if system == "isometric" else
                  {"mass": mass, "gravity": GRAVITY, "mass_rule": "0.9·F0·cos(φ_opt)/g, 4 significant digits",
                   "path": "origin ground (0,0,0); insertion at the origin of body 'mass' on a SliderJoint along ground +Y; l_MT = -y",
                   "body_inertia": [BODY_INERTIA] * 3, "start": "at rest; y by bisection such that the equilibrated tendon force is m·g (the first such y from the shortest path)"}),
        "excitation": ({"controller": "PrescribedController", "function": "Constant(1.0)",
                        "note": "excitation 1 for t >= 0; activation starts at the muscle's default_activation with the fiber equilibrated at it"}
                       if "excitation" not in case else
                       {"controller": "PrescribedController", "function": "PiecewiseLinearFunction", "ramp": case["excitation"]["ramp"],
                        "note": "ramp (t_start, t_stop, from, to), held at its ends; without activation dynamics the activation is the excitation (clamped to [minimum_activation, 1]) and the fiber starts equilibrated at its value at t = 0"}),
        "initial_state": initial_state,
        "equilibrium": {"fiber_length": lf0, "tendon_force": ft0, "musculotendon_length": lmt0},
        "integrator": {"method": "RungeKuttaMerson (Manager default)", "accuracy": ACCURACY, "output": "uniform grid dt = 0.0005 s via repeated Manager.integrate(i/2000)",
                       "dt": DT, "t_end": T_END, "rows": len(rows)},
        "self_consistency": {"max_abs_diff_acc1e-8_vs_1e-10": diffs},
        "columns": columns,
        "units": {c: UNITS[c] for c in columns},
        "signs": {"fiber_velocity": "positive when lengthening (OpenSim's sign)", "y": "height of the mass, l_MT = -y"},
    }
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / f"{name}.csv", "w") as f:
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(repr(float(r[i])) for i in keep) + "\n")
    (OUT / f"{name}.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"{name}: wrote {len(rows)} rows ({time.perf_counter() - t0:.1f} s)", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="accuracy 1e-6, print only")
    ap.add_argument("--only", nargs="*", help="case names")
    a = ap.parse_args()
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("error")
    print(osim.GetVersionAndDate(), flush=True)
    fulls = {key: load_full(key) for key in FILES}
    for case in CASES:
        if a.only and case["case"] not in a.only:
            continue
        for system in ("isometric", "suspended"):
            make_case(case, system, fulls[case["file"]], a.quick)
    if not a.quick and not a.only:
        properties = {"opensim_version": osim.GetVersionAndDate(), "generated_by": "tools/opensim-osim/make_references.py",
                      "note": "every Millard2012EquilibriumMuscle of each file as OpenSim uses it after Model(file).initSystem(): the muscle's own changes (active-FL minimum, FV slopes at vmax for the damped or undamped formulation) applied, optional curve properties as computed",
                      "files": all_properties()}
        OUT.mkdir(parents=True, exist_ok=True)
        (OUT / "properties.json").write_text(json.dumps(properties, indent=1) + "\n")
        print("wrote properties.json", flush=True)
    sys.stdout.flush()
    # (OpenSim's objects held by Python wrappers are not torn down in a safe order at exit)
    os._exit(0)


if __name__ == "__main__":
    main()
