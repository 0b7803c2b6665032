#!/usr/bin/env python3
"""OpenSim 4.6 reference traces for hillsim's "hinge" (link segment) system.

    python3 -m venv /tmp/osim && /tmp/osim/bin/pip install opensim==4.6 numpy
    /tmp/osim/bin/python tools/opensim-hinge/make_references.py [--quick] [--only CASE ...]

Writes tests/data/opensim/hinge/<case>.csv and <case>.json (README.md there is written by hand).
Made with OpenSim 4.6 from PyPI (`opensim` 4.6, version string 4.6-2026-06-22-85aaf64);
a run takes about 10 s. `--quick` runs at accuracy 1e-6 and prints only (writes nothing).

The system: one rigid segment on a PinJoint about ground z in the vertical x-y plane (x right, y up,
gravity (0, -g, 0)); both joint frames sit at the ground origin and the body origin, aligned, so the
coordinate value is the angle θ of the segment's x axis from ground +x, counter-clockwise positive.
The segment has mass m_s with its centre of mass at (c, 0) in its own frame and inertia I_com about
z at that centre (Ixx = Iyy = 1e-4, irrelevant in the plane). The load is a point mass: a second
Body "load" of mass m_L with zero inertia, welded (WeldJoint) to the segment at (d, 0); with
m_L = 0 the load body is left out. The muscle is a Millard2012EquilibriumMuscle on a two-point path:
origin fixed in ground at O = (ox, oy), insertion fixed in the segment at P = (px, py), so
l_MT(θ) = |O − R(θ)P|. The dynamics are I_joint θ̈ = r(θ) F_T − τ_g with
I_joint = I_com + m_s c² + m_L d², τ_g = (m_s c + m_L d) g cos θ and r = −dl_MT/dθ.

Start: θ = initial_angle, θ̇ = 0, activation 0.01, then model.equilibrateMuscles(state) (fibre in
static equilibrium with the path at rest). The coordinate is free (not locked or clamped, range
±100 rad). Excitation is 1 from t = 0 (PrescribedController, Constant(1.0)).

As for tests/data/opensim/sims/: the Manager's default integrator (RungeKuttaMerson) at accuracy
1e-10, stopped on every point of the 0.5 ms grid with repeated Manager.integrate(t) (1001 rows for
0.5 s). A second run at accuracy 1e-8 gives a self-consistency estimate of the reference's own
error (max |Δ| per column, in the JSON); one at 1e-12 a closer estimate. Printed checks (also stored in the JSON): OpenSim's moment
arm against −dl_MT/dθ of the closed form at several angles, and the residual of
I_joint θ̈ − (r F_T − τ_g) along the run.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import opensim as osim

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "opensim" / "hinge"
DT = 0.0005          # reporting grid, s (= 1/2000)
ACCURACY = 1e-10     # the reference
CHECK_ACCURACY = 1e-8  # the self-consistency run
FINE_ACCURACY = 1e-12  # a tighter one, for a closer error estimate
SEGMENT_IXX_IYY = 1e-4
COORD_RANGE = 100.0
ANGLE_LIMITS = (-3.0, 2.6)

# "elbow-flexion" muscle preset: biceps-like, lifts the 1.5 kg forearm + 2 kg load from horizontal
# to about 86° at 0.5 s, rising all the way (see README.md for why F0 is 400 N).
ELBOW_MUSCLE = {
    "max_isometric_force": 400.0,
    "optimal_fiber_length": 0.13,
    "tendon_slack_length": 0.15,
    "pennation_angle_at_optimal": 0.0,
    "max_contraction_velocity": 10.0,
    "fiber_damping": 0.1,
    "ignore_tendon_compliance": False,
    "ignore_activation_dynamics": False,
    "activation_time_constant": 0.01,
    "deactivation_time_constant": 0.04,
    "minimum_activation": 0.01,
}
INITIAL_ACTIVATION = 0.01

ELBOW = {
    "segment_mass": 1.5,
    "segment_com": 0.13,
    "segment_inertia": 0.01,
    "load_mass": 2.0,
    "load_distance": 0.30,
    "origin": [0.0, 0.28],
    "insertion": [0.04, 0.0],
    "initial_angle": 0.0,
    "initial_angular_velocity": 0.0,
    "gravity": 9.81,
}

CASES = [
    {"case": "elbow_elastic_damped", "description": "elbow-flexion preset: elastic tendon, fiber damping 0.1",
     "scenario": dict(ELBOW), "muscle": dict(ELBOW_MUSCLE), "t_end": 0.5},
    {"case": "elbow_rigid", "description": "elbow-flexion preset with a rigid tendon (ignore_tendon_compliance), fiber damping 0.1",
     "scenario": dict(ELBOW), "muscle": dict(ELBOW_MUSCLE, ignore_tendon_compliance=True), "t_end": 0.5},
    {"case": "elbow_undamped", "description": "elbow-flexion preset, elastic tendon, fiber damping 0 (OpenSim's inverse force-velocity path)",
     "scenario": dict(ELBOW), "muscle": dict(ELBOW_MUSCLE, fiber_damping=0.0), "t_end": 0.5},
    {"case": "fast_no_gravity", "description": "elbow geometry and muscle, no gravity and no load: a fast flexion (elastic tendon, damping 0.1); stays within [-3.0, 2.6] rad for the whole 0.5 s",
     "scenario": dict(ELBOW, gravity=0.0, load_mass=0.0), "muscle": dict(ELBOW_MUSCLE), "t_end": 0.5},
    {"case": "throw_like", "description": "a lighter lever and a second geometry (origin and insertion off the axes, start below horizontal), elbow muscle, elastic tendon, damping 0.1; no release",
     "scenario": {"segment_mass": 0.5, "segment_com": 0.15, "segment_inertia": 0.004, "load_mass": 0.2, "load_distance": 0.35,
                  "origin": [-0.02, 0.30], "insertion": [0.05, 0.01], "initial_angle": -0.5, "initial_angular_velocity": 0.0, "gravity": 9.81},
     "muscle": dict(ELBOW_MUSCLE), "t_end": 0.5},
]

COLUMNS = ["time", "joint_angle", "joint_angular_velocity", "tendon_force", "fiber_length", "activation",
           "musculotendon_length", "moment_arm", "fiber_velocity"]
UNITS = {"time": "s", "joint_angle": "rad", "joint_angular_velocity": "rad/s", "tendon_force": "N", "fiber_length": "m",
         "activation": "1", "musculotendon_length": "m", "moment_arm": "m", "fiber_velocity": "m/s"}


# ---- closed form ------------------------------------------------------------------------------
def rotate(theta, p):
    c, s = math.cos(theta), math.sin(theta)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def closed_form_length(sc, theta):
    rp = rotate(theta, sc["insertion"])
    return math.hypot(sc["origin"][0] - rp[0], sc["origin"][1] - rp[1])


def closed_form_moment_arm(sc, theta):
    """r = −dl_MT/dθ of l = |O − R(θ)P|: (O − RP)·(R'P)/l, R'P = (−(RP)_y, (RP)_x)."""
    o = sc["origin"]
    rp = rotate(theta, sc["insertion"])
    dx, dy = o[0] - rp[0], o[1] - rp[1]
    return (dx * (-rp[1]) + dy * rp[0]) / math.hypot(dx, dy)


def joint_inertia(sc):
    return sc["segment_inertia"] + sc["segment_mass"] * sc["segment_com"] ** 2 + sc["load_mass"] * sc["load_distance"] ** 2


def gravity_torque(sc, theta):
    return (sc["segment_mass"] * sc["segment_com"] + sc["load_mass"] * sc["load_distance"]) * sc["gravity"] * math.cos(theta)


# ---- OpenSim model ----------------------------------------------------------------------------
def build(case):
    sc, m = case["scenario"], case["muscle"]
    model = osim.Model()
    model.setName(case["case"])
    model.setGravity(osim.Vec3(0, -sc["gravity"], 0))
    ground = model.getGround()
    segment = osim.Body("segment", sc["segment_mass"], osim.Vec3(sc["segment_com"], 0, 0),
                        osim.Inertia(SEGMENT_IXX_IYY, SEGMENT_IXX_IYY, sc["segment_inertia"]))
    model.addBody(segment)
    pin = osim.PinJoint("hinge", ground, osim.Vec3(0), osim.Vec3(0), segment, osim.Vec3(0), osim.Vec3(0))
    coord = pin.updCoordinate()
    coord.setName("theta")
    coord.setRangeMin(-COORD_RANGE)
    coord.setRangeMax(COORD_RANGE)
    coord.set_clamped(False)
    coord.set_locked(False)
    coord.setDefaultValue(sc["initial_angle"])
    coord.setDefaultSpeedValue(sc["initial_angular_velocity"])
    model.addJoint(pin)
    if sc["load_mass"] > 0:
        load = osim.Body("load", sc["load_mass"], osim.Vec3(0), osim.Inertia(0, 0, 0))
        model.addBody(load)
        weld = osim.WeldJoint("load_weld", segment, osim.Vec3(sc["load_distance"], 0, 0), osim.Vec3(0), load, osim.Vec3(0), osim.Vec3(0))
        model.addJoint(weld)
    muscle = osim.Millard2012EquilibriumMuscle("muscle", m["max_isometric_force"], m["optimal_fiber_length"],
                                               m["tendon_slack_length"], m["pennation_angle_at_optimal"])
    muscle.addNewPathPoint("origin", ground, osim.Vec3(sc["origin"][0], sc["origin"][1], 0))
    muscle.addNewPathPoint("insertion", segment, osim.Vec3(sc["insertion"][0], sc["insertion"][1], 0))
    muscle.set_max_contraction_velocity(m["max_contraction_velocity"])
    muscle.set_ignore_tendon_compliance(m["ignore_tendon_compliance"])
    muscle.set_ignore_activation_dynamics(m["ignore_activation_dynamics"])
    muscle.setFiberDamping(m["fiber_damping"])
    muscle.setActivationTimeConstant(m["activation_time_constant"])
    muscle.setDeactivationTimeConstant(m["deactivation_time_constant"])
    muscle.setMinimumActivation(m["minimum_activation"])
    muscle.setDefaultActivation(INITIAL_ACTIVATION)
    muscle.setDefaultFiberLength(m["optimal_fiber_length"])  # as in sims/; the equilibrium replaces it
    model.addForce(muscle)
    controller = osim.PrescribedController()
    controller.setName("excitation")
    controller.addActuator(muscle)
    controller.prescribeControlForActuator("muscle", osim.Constant(1.0))
    model.addController(controller)
    state = model.initSystem()
    coord = model.getCoordinateSet().get("theta")
    muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get("muscle"))
    coord.setValue(state, sc["initial_angle"])
    coord.setSpeedValue(state, sc["initial_angular_velocity"])
    muscle.setActivation(state, INITIAL_ACTIVATION)
    model.equilibrateMuscles(state)
    model.realizeAcceleration(state)
    return model, state, muscle, coord


def sample(model, st, muscle, coord):
    model.realizeDynamics(st)
    # the moment arm on a copy, so the integrator's own state is not touched
    r = muscle.computeMomentArm(osim.State(st), coord)
    return [st.getTime(), coord.getValue(st), coord.getSpeedValue(st), muscle.getTendonForce(st), muscle.getFiberLength(st),
            muscle.getActivation(st), muscle.getLength(st), r, muscle.getFiberVelocity(st)]


def run_grid(case, accuracy):
    """Rows on the grid (repeated Manager.integrate(t)), the dynamics residual, and the state count."""
    model, state, muscle, coord = build(case)
    sc = case["scenario"]
    ij = joint_inertia(sc)
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(s)
    n = int(round(case["t_end"] / DT))
    rows, worst_residual = [], 0.0
    for i in range(n + 1):
        st = s if i == 0 else manager.integrate(i / 2000.0)
        row = sample(model, st, muscle, coord)
        model.realizeAcceleration(st)
        residual = ij * coord.getAccelerationValue(st) - (row[7] * row[3] - gravity_torque(sc, row[1]))
        worst_residual = max(worst_residual, abs(residual))
        rows.append(row)
    return rows, worst_residual, manager.getStateStorage().getSize()


def single_call_steps(case, accuracy):
    model, state, _, _ = build(case)
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.initialize(s)
    manager.integrate(case["t_end"])
    return manager.getStateStorage().getSize() - 1


def moment_arm_check(case, angles=(-2.5, -1.0, -0.5, 0.0, 0.3, 0.8, 1.2, 1.5, 2.0, 2.5)):
    model, state, muscle, coord = build(case)
    out = []
    for th in angles:
        s = osim.State(state)
        coord.setValue(s, th)
        model.realizePosition(s)
        r_os = muscle.computeMomentArm(s, coord)
        l_os = muscle.getLength(s)
        out.append({"angle": th, "opensim_moment_arm": r_os, "closed_form_minus_dl_dtheta": closed_form_moment_arm(case["scenario"], th),
                    "opensim_length": l_os, "closed_form_length": closed_form_length(case["scenario"], th)})
    return out


# ---- what OpenSim reports ---------------------------------------------------------------------
def properties(obj):
    """All properties of an OpenSim object as Python values (curves excluded)."""
    out = {}
    for i in range(obj.getNumProperties()):
        p = obj.getPropertyByIndex(i)
        name = p.getName()
        if p.isObjectProperty() or name in ("appliesForce", "path", "GeometryPath"):
            continue
        getter = getattr(obj, "get_" + name, None)
        if getter is not None:  # the typed getter: toString() rounds to 6 digits
            value = getter()
            out[name] = value if isinstance(value, (bool, int, float, str)) else str(value)
        else:
            out[name] = p.toString()
    return out


def curves_report(muscle):
    a, fv = muscle.getActiveForceLengthCurve(), muscle.getForceVelocityCurve()
    fp, t = muscle.getFiberForceLengthCurve(), muscle.getTendonForceLengthCurve()
    return {
        "note": "read from the muscle of the initialised model: the values in use (OpenSim changes the active-FL minimum and the FV slopes at vmax for damping >= 0.001 or a rigid tendon; see tests/data/opensim/README.md)",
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


def key_numbers(rows):
    col = {c: [r[i] for r in rows] for i, c in enumerate(COLUMNS)}
    th, f, t = col["joint_angle"], col["tendon_force"], col["time"]
    imax, imin, ifmax = th.index(max(th)), th.index(min(th)), f.index(max(f))
    half = [i for i in range(len(rows)) if rows[i][3] >= rows[0][3] + 0.5 * (max(f) - rows[0][3])]
    return {
        "t_end": t[-1], "angle_final": th[-1], "angle_final_deg": math.degrees(th[-1]), "angular_velocity_final": col["joint_angular_velocity"][-1],
        "angle_max": th[imax], "t_angle_max": t[imax], "angle_min": th[imin], "t_angle_min": t[imin],
        "angular_velocity_max": max(col["joint_angular_velocity"]), "angular_velocity_min": min(col["joint_angular_velocity"]),
        "tendon_force_initial": f[0], "tendon_force_max": f[ifmax], "t_tendon_force_max": t[ifmax], "tendon_force_final": f[-1],
        "t_first_half_force_rise": t[half[0]] if half else None,
        "fiber_length_initial": col["fiber_length"][0], "fiber_length_min": min(col["fiber_length"]), "fiber_length_max": max(col["fiber_length"]),
        "fiber_velocity_min": min(col["fiber_velocity"]), "fiber_velocity_max": max(col["fiber_velocity"]),
        "moment_arm_min": min(col["moment_arm"]), "moment_arm_max": max(col["moment_arm"]),
        "activation_final": col["activation"][-1],
    }


def make_case(case, quick):
    name, sc = case["case"], case["scenario"]
    t0 = time.perf_counter()
    model, state, muscle, coord = build(case)
    init = sample(model, osim.State(state), muscle, coord)
    names = model.getStateVariableNames()
    initial_state = {names.get(i): model.getStateVariableValue(state, names.get(i)) for i in range(names.getSize())}

    acc = 1e-6 if quick else ACCURACY
    rows, residual, n_states = run_grid(case, acc)
    th = [r[1] for r in rows]
    if not (ANGLE_LIMITS[0] <= min(th) and max(th) <= ANGLE_LIMITS[1]):
        raise SystemExit(f"{name}: the angle leaves {ANGLE_LIMITS} ({min(th)}, {max(th)}); shorten t_end")
    checks = moment_arm_check(case)
    worst_r = max(abs(c["opensim_moment_arm"] - c["closed_form_minus_dl_dtheta"]) for c in checks)
    worst_l = max(abs(c["opensim_length"] - c["closed_form_length"]) for c in checks)
    print(f"{name}: moment arm vs closed-form -dl/dθ at {len(checks)} angles: max |Δr| = {worst_r:.2e} m; |Δl_MT| = {worst_l:.2e} m; "
          f"r(θ0) OpenSim {init[7]:+.6f} m, closed form {closed_form_moment_arm(sc, sc['initial_angle']):+.6f} m")
    print(f"{name}: dynamics residual max |I θ̈ − (r F_T − τ_g)| = {residual:.2e} N·m")
    kn = key_numbers(rows)
    print(f"{name}: θ(t_end={kn['t_end']}) = {kn['angle_final']:.6f} rad ({kn['angle_final_deg']:.2f}°), θ max {kn['angle_max']:.4f} at {kn['t_angle_max']} s, "
          f"θ min {kn['angle_min']:.4f}; F_T max {kn['tendon_force_max']:.3f} N at {kn['t_tendon_force_max']} s; l_f0 = {init[4]:.9f} m "
          f"({init[4] / case['muscle']['optimal_fiber_length']:.4f} l_opt)", flush=True)
    if quick:
        return
    rows_check, _, _ = run_grid(case, CHECK_ACCURACY)
    diffs = {c: max(abs(a[i] - b[i]) for a, b in zip(rows, rows_check)) for i, c in enumerate(COLUMNS) if c != "time"}
    rows_fine, _, _ = run_grid(case, FINE_ACCURACY)
    diffs_fine = {c: max(abs(a[i] - b[i]) for a, b in zip(rows, rows_fine)) for i, c in enumerate(COLUMNS) if c != "time"}
    print(f"{name}: acc 1e-8 vs 1e-10: max |Δθ| = {diffs['joint_angle']:.2e} rad, |ΔF_T| = {diffs['tendon_force']:.2e} N; "
          f"acc 1e-12 vs 1e-10: |Δθ| = {diffs_fine['joint_angle']:.2e} rad, |ΔF_T| = {diffs_fine['tendon_force']:.2e} N")
    steps = {"steps_single_call_integrate_acc1e-10": single_call_steps(case, ACCURACY), "steps_single_call_integrate_acc1e-8": single_call_steps(case, CHECK_ACCURACY)}

    m = case["muscle"]
    meta = {
        "case": name,
        "description": case["description"],
        "opensim_version": osim.GetVersionAndDate(),
        "generated_by": "tools/opensim-hinge/make_references.py",
        "scenario": sc,
        "initial_activation": INITIAL_ACTIVATION,
        "gravity_vector": [0.0, -sc["gravity"], 0.0],
        "derived": {"joint_inertia": joint_inertia(sc), "gravity_torque_coefficient": (sc["segment_mass"] * sc["segment_com"] + sc["load_mass"] * sc["load_distance"]) * sc["gravity"],
                    "note": "I_joint θ̈ = r(θ) F_T − τ_g; I_joint = I_com + m_s c² + m_L d²; τ_g = coefficient · cos θ; r = −dl_MT/dθ, l_MT = |O − R(θ)P|"},
        "model": {
            "joint": "PinJoint 'hinge' ground→segment, both frames at the origins with no rotation; coordinate 'theta' (about z) = θ",
            "coordinate": {"range": [-COORD_RANGE, COORD_RANGE], "clamped": False, "locked": False},
            "segment_body": {"name": "segment", "mass": sc["segment_mass"], "mass_center": [sc["segment_com"], 0.0, 0.0],
                             "inertia_about_com": [SEGMENT_IXX_IYY, SEGMENT_IXX_IYY, sc["segment_inertia"], 0.0, 0.0, 0.0]},
            "load": ("Body 'load', mass load_mass, mass centre at its origin, inertia 0 (a point mass), WeldJoint to the segment at (load_distance, 0, 0)"
                     if sc["load_mass"] > 0 else "none (load_mass = 0: no load body)"),
            "path": {"origin": {"frame": "ground", "location": [sc["origin"][0], sc["origin"][1], 0.0]},
                     "insertion": {"frame": "segment", "location": [sc["insertion"][0], sc["insertion"][1], 0.0]}},
        },
        "muscle_requested": m,
        "muscle": properties(muscle),
        "muscle_derived": {"minimum_fiber_length": muscle.getMinimumFiberLength(), "minimum_fiber_length_along_tendon": muscle.getMinimumFiberLengthAlongTendon()},
        "curves": curves_report(muscle),
        "excitation": {"controller": "PrescribedController", "function": "Constant(1.0)",
                       "note": "excitation 1 for t >= 0; activation starts at initial_activation with the fibre equilibrated at it (step at t = 0^-)"},
        "initial_state": initial_state,
        "equilibrium": {"method": "coordinate value = initial_angle, speed = initial_angular_velocity, activation = initial_activation, then model.equilibrateMuscles(state)",
                        "fiber_length": init[4], "norm_fiber_length": init[4] / m["optimal_fiber_length"], "tendon_force": init[3],
                        "musculotendon_length": init[6], "moment_arm": init[7], "fiber_velocity": init[8],
                        "initial_angular_acceleration": coord.getAccelerationValue(state)},
        "integrator": {"method": "RungeKuttaMerson (Manager default)", "accuracy": ACCURACY, "min_max_step": "OpenSim Manager defaults",
                       "output": "uniform grid dt = 0.0005 s via repeated Manager.integrate(i/2000)", "dt": DT, "t_end": case["t_end"],
                       "rows": len(rows), "states_recorded_grid_run": n_states, **steps},
        "self_consistency": {"note": "max |column(acc) − column(acc 1e-10)| on the grid. acc 1e-8 is the requested (pessimistic) estimate of the reference's own error; acc 1e-12 is a closer one",
                             "max_abs_diff_acc1e-8_vs_1e-10": diffs,
                             "max_abs_diff_acc1e-12_vs_1e-10": diffs_fine},
        "checks": {"moment_arm_vs_closed_form": {"max_abs_diff_moment_arm": worst_r, "max_abs_diff_length": worst_l, "samples": checks},
                   "dynamics_residual_max_abs_Nm": residual,
                   "moment_arm_sign": "OpenSim's computeMomentArm = −dl_MT/dθ (positive when the muscle shortens as θ increases) = hillsim's r"},
        "key_numbers": kn,
        "columns": COLUMNS,
        "units": UNITS,
        "signs": {"joint_angle": "counter-clockwise from ground +x", "moment_arm": "−dl_MT/dθ (OpenSim's sign)",
                  "fiber_velocity": "positive when lengthening (OpenSim's sign)"},
    }
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / f"{name}.csv", "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    (OUT / f"{name}.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"{name}: wrote {len(rows)} rows ({time.perf_counter() - t0:.1f} s)", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="accuracy 1e-6, print only")
    ap.add_argument("--only", nargs="*", help="case names")
    a = ap.parse_args()
    osim.Logger.removeFileSink()
    osim.Logger.setLevelString("error")
    print(osim.GetVersionAndDate())
    for case in CASES:
        if a.only and case["case"] not in a.only:
            continue
        make_case(case, a.quick)


if __name__ == "__main__":
    sys.exit(main())
