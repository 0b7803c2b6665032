#!/usr/bin/env python3
"""OpenSim 4.6 reference traces for a work loop: a sinusoidal length change with a phased pulse train.

    python3 -m venv /tmp/osim && /tmp/osim/bin/pip install opensim==4.6 numpy
    /tmp/osim/bin/python tools/opensim-workloop/make_references.py [--quick] [--only CASE ...]

Writes tests/data/opensim/workloop/<case>.csv and <case>.json (README.md there is written by hand).
Made with OpenSim 4.6 from PyPI (`opensim` 4.6, version string 4.6-2026-06-22-85aaf64); a run of both
cases takes about 2 minutes. `--quick` runs at accuracy 1e-6 and prints only (writes nothing).

The system: ground and a body "sled" (1 kg, irrelevant) on a SliderJoint along ground x, both joint
frames at the origins and unrotated, so the coordinate "x" is the sled's x position. The coordinate is
PRESCRIBED (Coordinate.setPrescribedFunction + setDefaultIsPrescribed(True)) as
x(t) = mean + amplitude·sin(2π f t + phase), OpenSim's Sine(amplitude, omega = 2πf, phase, offset = mean).
OpenSim enforces a prescribed coordinate as a constraint on an integrated q, so the Manager's constraint
tolerance is set to 1e-15 (the default leaves |x − sine| at about 3e-14 m at accuracy 1e-10, 6e-9 m at 1e-6).
A Millard2012EquilibriumMuscle runs from ground (0,0,0) to the sled's origin: l_MT = |x| = x.
Gravity is zero (it would act on the sled only, whose motion is prescribed).

The excitation is a PrescribedController with a PiecewiseConstantFunction: 1 on [t_on + kT, t_on + kT + w)
for k = 0, 1, 2, and 0 otherwise. AT an edge time OpenSim's PiecewiseConstantFunction follows no continuity rule
(a binary search picks y_m or y_{m-1} at an interior knot): here the rising edges take the new value 1, the interior
falling edges the old value 1, and the last knot the new value 0; 1e-13 s off an edge the value is the intended
one. The JSON lists every edge. Every edge is a multiple of 1/8 s, exactly on both output grids, so no
integrator step straddles one. The excitation between pulses is 0, not clamped to min_control = 0.01; the
activation state keeps falling below a_min (the reported activation is clamped), see the JSON.

Start: activation 0.01, then model.equilibrateMuscles(state) with the path at its t = 0 length and speed.
OpenSim's Millard equilibrium does not use the path's speed (checked: the fibre length is bit-identical for
path speeds 0, ±1 m/s and for computeFiberEquilibrium(s, solveStaticEquilibrium=True)); it is the static one.

As in tests/data/opensim/hinge/: the Manager's default integrator (RungeKuttaMerson) at accuracy 1e-10,
stopped on every point of the 0.5 ms grid with repeated Manager.integrate(t) (3001 rows for 1.5 s). Runs at
1e-8 and 1e-12 give the self-consistency (max |Δ| per column, in the JSON). The net work per cycle
W_k = −∫_{kT}^{(k+1)T} F_T v_MT dt (positive: the muscle did work on the apparatus) is Simpson's rule on the
0.5 ms grid, and again on the grid of a second 1e-10 run stopped every 0.05 ms.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import opensim as osim

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "tests" / "data" / "opensim" / "workloop"
STEPS_PER_S = 2000          # reporting grid: dt = 1/2000 s = 0.5 ms
FINE_STEPS_PER_S = 20000    # the work cross-check run: dt = 0.05 ms
ACCURACY = 1e-10            # the reference
CHECK_ACCURACY = 1e-8       # the self-consistency run
FINE_ACCURACY = 1e-12       # a tighter one, for a closer error estimate
CONSTRAINT_TOLERANCE = 1e-15  # Manager.setIntegratorConstraintTolerance, all runs
INITIAL_ACTIVATION = 0.01
SLED_MASS = 1.0
SLED_INERTIA = 1e-3
COORD_RANGE = 10.0

# hillsim's "millard" presets, as in tests/data/opensim/sims/ (elastic tendon, damping 0.1)
MUSCLE = {
    "max_isometric_force": 20.0,
    "optimal_fiber_length": 0.2,
    "tendon_slack_length": 0.1,
    "pennation_angle_at_optimal": 0.0,
    "max_contraction_velocity": 10.0,
    "fiber_damping": 0.1,
    "ignore_tendon_compliance": False,
    "ignore_activation_dynamics": False,
    "activation_time_constant": 0.01,
    "deactivation_time_constant": 0.04,
    "minimum_activation": 0.01,
}

SINE = {"mean": 0.3, "amplitude": 0.01, "frequency": 2.0, "phase": 0.0}
PULSES = {"period": 0.5, "width": 0.125, "count": 3, "high": 1.0, "low": 0.0}
T_END = 1.5

CASES = [
    {"case": "stim_shortening", "t_on": 0.125,
     "description": "pulse at the longest length, t_on = 0.125 s: stimulated through the shortening half-cycle (0.125→0.375 s of each 0.5 s cycle)"},
    {"case": "stim_lengthening", "t_on": 0.375,
     "description": "pulse at the shortest length, t_on = 0.375 s: stimulated through the lengthening half-cycle (0.375→0.625 s, i.e. 0.375→0.5 and 0→0.125 of the next cycle)"},
]

COLUMNS = ["time", "musculotendon_length", "musculotendon_velocity", "tendon_force", "fiber_length", "fiber_velocity",
           "activation", "excitation"]
UNITS = {"time": "s", "musculotendon_length": "m", "musculotendon_velocity": "m/s", "tendon_force": "N",
         "fiber_length": "m", "fiber_velocity": "m/s", "activation": "1", "excitation": "1"}
IDX = {c: i for i, c in enumerate(COLUMNS)}


# ---- the prescribed functions -----------------------------------------------------------------
def omega():
    return 2.0 * math.pi * SINE["frequency"]


def sine_value(t):
    """As OpenSim's Sine::calcValue: amplitude·sin(omega·t + phase) + offset."""
    return SINE["amplitude"] * math.sin(omega() * t + SINE["phase"]) + SINE["mean"]


def sine_speed(t):
    return SINE["amplitude"] * omega() * math.cos(omega() * t + SINE["phase"])


def edges(t_on):
    """(time, value) breakpoints of the pulse train; the value holds from that time on."""
    pts = [(0.0, PULSES["low"])]
    for k in range(PULSES["count"]):
        start = t_on + k * PULSES["period"]
        pts += [(start, PULSES["high"]), (start + PULSES["width"], PULSES["low"])]
    return pts


def excitation_intended(t_on, t):
    for k in range(PULSES["count"]):
        start = t_on + k * PULSES["period"]
        if start <= t < start + PULSES["width"]:
            return PULSES["high"]
    return PULSES["low"]


# ---- OpenSim model ----------------------------------------------------------------------------
def build(case, prescribed=True):
    m = MUSCLE
    model = osim.Model()
    model.setName(case["case"])
    model.setGravity(osim.Vec3(0))
    ground = model.getGround()
    sled = osim.Body("sled", SLED_MASS, osim.Vec3(0), osim.Inertia(SLED_INERTIA, SLED_INERTIA, SLED_INERTIA))
    model.addBody(sled)
    slider = osim.SliderJoint("slider", ground, osim.Vec3(0), osim.Vec3(0), sled, osim.Vec3(0), osim.Vec3(0))
    coord = slider.updCoordinate()
    coord.setName("x")
    coord.setRangeMin(-COORD_RANGE)
    coord.setRangeMax(COORD_RANGE)
    coord.set_clamped(False)
    coord.set_locked(False)
    coord.setDefaultValue(sine_value(0.0))
    coord.setDefaultSpeedValue(sine_speed(0.0) if prescribed else 0.0)
    if prescribed:
        coord.setPrescribedFunction(osim.Sine(SINE["amplitude"], omega(), SINE["phase"], SINE["mean"]))
        coord.setDefaultIsPrescribed(True)
    model.addJoint(slider)
    muscle = osim.Millard2012EquilibriumMuscle("muscle", m["max_isometric_force"], m["optimal_fiber_length"],
                                               m["tendon_slack_length"], m["pennation_angle_at_optimal"])
    muscle.addNewPathPoint("origin", ground, osim.Vec3(0))
    muscle.addNewPathPoint("insertion", sled, osim.Vec3(0))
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
    pulse = osim.PiecewiseConstantFunction()
    for x, y in edges(case["t_on"]):
        pulse.addPoint(x, y)
    controller = osim.PrescribedController()
    controller.setName("excitation")
    controller.addActuator(muscle)
    controller.prescribeControlForActuator("muscle", pulse)
    model.addController(controller)
    state = model.initSystem()
    coord = model.getCoordinateSet().get("x")
    muscle = osim.Millard2012EquilibriumMuscle.safeDownCast(model.getMuscles().get("muscle"))
    muscle.setActivation(state, INITIAL_ACTIVATION)
    model.equilibrateMuscles(state)
    model.realizeAcceleration(state)
    return model, state, muscle, coord


def sample(model, st, muscle):
    model.realizeDynamics(st)
    return [st.getTime(), muscle.getLength(st), muscle.getLengtheningSpeed(st), muscle.getTendonForce(st),
            muscle.getFiberLength(st), muscle.getFiberVelocity(st), muscle.getActivation(st), muscle.getExcitation(st)]


def activation_rate_formula(u, a_state):
    """OpenSim's first-order activation rate as observed: u clamped to [0, 1] (not to a_min), the activation
    state clamped to [a_min, 1]; τ = τ_a(0.5 + 1.5a) when u > a, else τ_d/(0.5 + 1.5a)."""
    amin = MUSCLE["minimum_activation"]
    uc, ac = min(max(u, 0.0), 1.0), min(max(a_state, amin), 1.0)
    tau = (MUSCLE["activation_time_constant"] * (0.5 + 1.5 * ac) if uc > ac
           else MUSCLE["deactivation_time_constant"] / (0.5 + 1.5 * ac))
    return (uc - ac) / tau


def run_grid(case, accuracy, steps_per_s=STEPS_PER_S):
    """Rows on the grid (repeated Manager.integrate(t)), the raw activation state, and the checks along the run."""
    model, state, muscle, coord = build(case)
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.setIntegratorConstraintTolerance(CONSTRAINT_TOLERANCE)
    manager.initialize(s)
    n = int(round(T_END * steps_per_s))
    knots = {round(x * steps_per_s): x for x, _ in edges(case["t_on"])[1:]}
    rows, raw = [], []
    chk = {"max_abs_coordinate_minus_sine": 0.0, "max_abs_coordinate_speed_minus_sine_derivative": 0.0,
           "max_abs_musculotendon_length_minus_coordinate": 0.0, "max_abs_musculotendon_velocity_minus_coordinate_speed": 0.0,
           "max_abs_excitation_minus_intended_off_edges": 0.0, "max_abs_activation_rate_minus_formula": 0.0,
           "max_abs_activation_in_active_force_minus_reported": 0.0,
           "min_activation": 1.0, "min_activation_state": 1.0, "min_excitation": 1.0}
    for i in range(n + 1):
        t = i / steps_per_s
        st = s if i == 0 else manager.integrate(t)
        row = sample(model, st, muscle)
        model.realizeAcceleration(st)
        x, v = coord.getValue(st), coord.getSpeedValue(st)
        a_state = model.getStateVariableValue(st, "/forceset/muscle/activation")
        da = model.getStateVariableDerivativeValue(st, "/forceset/muscle/activation")
        u_err = 0.0 if i in knots else row[IDX["excitation"]] - excitation_intended(case["t_on"], t)
        for key, val in (("max_abs_coordinate_minus_sine", x - sine_value(t)),
                         ("max_abs_coordinate_speed_minus_sine_derivative", v - sine_speed(t)),
                         ("max_abs_musculotendon_length_minus_coordinate", row[IDX["musculotendon_length"]] - x),
                         ("max_abs_musculotendon_velocity_minus_coordinate_speed", row[IDX["musculotendon_velocity"]] - v),
                         ("max_abs_excitation_minus_intended_off_edges", u_err),
                         ("max_abs_activation_rate_minus_formula", da - activation_rate_formula(row[IDX["excitation"]], a_state))):
            chk[key] = max(chk[key], abs(val))
        chk["min_activation"] = min(chk["min_activation"], row[IDX["activation"]])
        flfv = muscle.getActiveForceLengthMultiplier(st) * muscle.getForceVelocityMultiplier(st)
        if flfv > 1e-6:
            a_force = muscle.getActiveFiberForce(st) / (MUSCLE["max_isometric_force"] * flfv)
            chk["max_abs_activation_in_active_force_minus_reported"] = max(chk["max_abs_activation_in_active_force_minus_reported"], abs(a_force - row[IDX["activation"]]))
        chk["min_activation_state"] = min(chk["min_activation_state"], a_state)
        chk["min_excitation"] = min(chk["min_excitation"], row[IDX["excitation"]])
        rows.append(row)
        raw.append(a_state)
    chk["states_recorded"] = manager.getStateStorage().getSize()
    chk["excitation_at_edge_rows"] = [{"t": rows[i][0], "excitation": rows[i][IDX["excitation"]]} for i in sorted(knots) if i <= n]
    return rows, raw, chk


def rising_edges_report(case, rows, raw):
    """The raw activation state at each rising edge and the onset delay it causes (reported a stays at a_min until the state is back at a_min)."""
    amin = MUSCLE["minimum_activation"]
    rate = (1.0 - amin) / (MUSCLE["activation_time_constant"] * (0.5 + 1.5 * amin))
    out = []
    for k in range(PULSES["count"]):
        te = case["t_on"] + k * PULSES["period"]
        i = int(round(te * STEPS_PER_S))
        first = next(j for j in range(i, len(rows)) if rows[j][IDX["activation"]] > amin)
        out.append({"t_edge": te, "activation_state_at_edge": raw[i], "activation_reported_at_edge": rows[i][IDX["activation"]],
                    "onset_delay_s": max(0.0, (amin - raw[i]) / rate),
                    "first_grid_time_with_activation_above_minimum": rows[first][0]})
    return {"rate_while_state_below_minimum": rate,
            "note": "onset_delay = (a_min − state)/rate: while the state is below a_min the rate is (1 − a_min)/(τ_a(0.5 + 1.5 a_min)) and the reported activation is a_min",
            "edges": out}


def single_call_steps(case, accuracy):
    model, state, _, _ = build(case)
    s = osim.State(state)
    s.setTime(0.0)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(accuracy)
    manager.setIntegratorConstraintTolerance(CONSTRAINT_TOLERANCE)
    manager.initialize(s)
    manager.integrate(T_END)
    return manager.getStateStorage().getSize() - 1


# ---- work -------------------------------------------------------------------------------------
def simpson(y, h):
    n = len(y) - 1
    if n % 2:
        raise ValueError("Simpson's rule needs an even number of intervals")
    return h / 3.0 * (y[0] + y[-1] + 4.0 * sum(y[1:n:2]) + 2.0 * sum(y[2:n - 1:2]))


def work_per_cycle(rows, steps_per_s, stride=1):
    """W_k = −∫ F_T v_MT dt over cycle k by Simpson's rule on every stride-th grid point."""
    per = int(round(PULSES["period"] * steps_per_s))
    h = stride / steps_per_s
    out = []
    for k in range(PULSES["count"]):
        seg = rows[k * per:(k + 1) * per + 1:stride]
        out.append(-simpson([r[IDX["tendon_force"]] * r[IDX["musculotendon_velocity"]] for r in seg], h))
    return out


def quadrature_convergence(rows_05):
    """Simpson on every 1st, 2nd, 5th and 10th point of the 0.05 ms run (grids of 0.05, 0.1, 0.25 and 0.5 ms; the edges stay on
    panel boundaries): how far each is from the 0.05 ms value."""
    strides = (1, 2, 5, 10)
    by = {st: work_per_cycle(rows_05, FINE_STEPS_PER_S, stride=st) for st in strides}
    return {"grid_s": [st / FINE_STEPS_PER_S for st in strides],
            "net_work_per_cycle_J": [by[st] for st in strides],
            "minus_0p05ms_value_J": [[w - w1 for w, w1 in zip(by[st], by[1])] for st in strides],
            "note": ("rows: grids 0.05, 0.1, 0.25, 0.5 ms; the differences do not fall off at one clean order because F_T has kinks inside "
                     "panels (the reported activation leaves a_min 0.08–0.25 ms after a rising edge and returns to it during the decay); "
                     "the 0.1 ms − 0.05 ms differences bound the quadrature error left in the 0.05 ms value")}


def work_split(rows, steps_per_s):
    """Per cycle: the work done while the path shortens (v < 0) and while it lengthens, Simpson on each half-cycle."""
    per = int(round(PULSES["period"] * steps_per_s))
    q = per // 4  # phase 0: lengthening on [0, T/4) and [3T/4, T), shortening on [T/4, 3T/4)
    h = 1.0 / steps_per_s
    out = []
    for k in range(PULSES["count"]):
        b = k * per
        f = [-r[IDX["tendon_force"]] * r[IDX["musculotendon_velocity"]] for r in rows[b:b + per + 1]]
        sh = simpson(f[q:3 * q + 1], h)
        ln = simpson(f[0:q + 1], h) + simpson(f[3 * q:per + 1], h)
        out.append({"shortening_half": sh, "lengthening_half": ln})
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


def functions_report(model, case):
    coord = model.getCoordinateSet().get("x")
    sine = osim.Sine.safeDownCast(coord.getPrescribedFunction())
    sp = {k: osim.PropertyHelper.getValueDouble(sine.getPropertyByName(k)) for k in ("amplitude", "omega", "phase", "offset")}
    ctrl = osim.PrescribedController.safeDownCast(model.getControllerSet().get("excitation"))
    pulse = osim.PiecewiseConstantFunction.safeDownCast(ctrl.get_ControlFunctions().get(0))
    pts = edges(case["t_on"])
    per_edge = []
    for m, (x, y) in enumerate(pts[1:], start=1):
        at = pulse.calcValue(osim.Vector(1, x))
        probe = {f"{dx:+.0e}": pulse.calcValue(osim.Vector(1, x + dx)) for dx in (-1e-12, -3e-13, -1e-13, 1e-13, 3e-13, 1e-12)}
        per_edge.append({"t": x, "kind": "rising" if y > pts[m - 1][1] else "falling", "value_before": pts[m - 1][1], "value_after": y,
                         "value_at_edge": at, "takes": "new value (right-continuous)" if at == y else "old value (left-continuous)",
                         "last_knot": m == len(pts) - 1, "values_at_offsets": probe})
    rising = {e["takes"] for e in per_edge if e["kind"] == "rising"}
    falling_inner = {e["takes"] for e in per_edge if e["kind"] == "falling" and not e["last_knot"]}
    convention = (f"at the edge time itself: rising edges take {' / '.join(sorted(rising))}; the interior falling edges take "
                  f"{' / '.join(sorted(falling_inner))}; the last knot (the final falling edge) takes the new value 0. So at every edge time "
                  "except the last knot the excitation is 1 (the first two pulses are closed intervals [t_on + kT, t_on + kT + w], the last "
                  "is [t_on + 2T, t_on + 2T + w)). Off the edges (already 1e-12 s away) it is the intended right-continuous pulse.")
    rule = ("OpenSim 4.6 PiecewiseConstantFunction::calcValue: y_0 if x <= x_0 (or equal within a round-off tolerance, observed between 1e-13 and 3e-13), "
            "y_{n-1} if x >= x_{n-1} (same tolerance), otherwise a binary search that stops at the first k it visits with x_k <= x <= x_{k+1} and returns y_k; "
            "at an interior knot x_m the result (y_m or y_{m-1}) therefore depends on the search path, not on a continuity rule")
    return {
        "musculotendon_length": {
            "opensim": f"Coordinate 'x' of SliderJoint 'slider', prescribed (setDefaultIsPrescribed(True)) by "
                       f"Sine(amplitude={sp['amplitude']!r}, omega={sp['omega']!r}, phase={sp['phase']!r}, offset={sp['offset']!r}) (read back from OpenSim)",
            "formula": "l_MT(t) = x(t) = offset + amplitude·sin(omega·t + phase); v_MT = amplitude·omega·cos(omega·t + phase)",
            **sp,
            "frequency": SINE["frequency"], "period": 1.0 / SINE["frequency"],
            "amplitude_over_optimal_fiber_length": SINE["amplitude"] / MUSCLE["optimal_fiber_length"],
            "longest_at": [0.125 + k * 0.5 for k in range(3)], "shortest_at": [0.375 + k * 0.5 for k in range(3)],
            "note": "phase 0: at t = 0 the length is the mean and lengthening; lengthening on [kT, kT+T/4) and [kT+3T/4, (k+1)T), shortening on [kT+T/4, kT+3T/4)",
        },
        "excitation": {
            "opensim": "PrescribedController 'excitation' on 'muscle' with a PiecewiseConstantFunction",
            "points_x": [pulse.getX(i) for i in range(pulse.getNumberOfPoints())],
            "points_y": [pulse.getY(i) for i in range(pulse.getNumberOfPoints())],
            "t_on": case["t_on"], "period": PULSES["period"], "width": PULSES["width"], "duty": PULSES["width"] / PULSES["period"],
            "pulses": PULSES["count"], "high": PULSES["high"], "low": PULSES["low"],
            "on_intervals": [[case["t_on"] + k * PULSES["period"], case["t_on"] + k * PULSES["period"] + PULSES["width"]] for k in range(PULSES["count"])],
            "edge_convention": convention,
            "edge_rule_from_source": rule,
            "edges": per_edge,
            "effect_on_dynamics": "none beyond the integrator's error control: the value at a single instant has measure zero; the integrator stops on every edge (all are multiples of 1/8 s on the grid), and the one stage of the adjacent step evaluated exactly at the edge is absorbed by the step-size control (see self_consistency)",
            "outside_points": "before the first point and after the last the value of the nearest point is held (0)",
        },
    }


def key_numbers(rows):
    col = {c: [r[i] for r in rows] for i, c in enumerate(COLUMNS)}
    f, t = col["tendon_force"], col["time"]
    per = int(round(PULSES["period"] * STEPS_PER_S))
    cycles = []
    for k in range(PULSES["count"]):
        seg = range(k * per, (k + 1) * per + 1)
        imax = max(seg, key=lambda i: f[i])
        imin = min(seg, key=lambda i: f[i])
        cycles.append({"tendon_force_max": f[imax], "t_tendon_force_max": t[imax], "tendon_force_min": f[imin], "t_tendon_force_min": t[imin],
                       "fiber_length_min": min(col["fiber_length"][i] for i in seg), "fiber_length_max": max(col["fiber_length"][i] for i in seg),
                       "fiber_velocity_min": min(col["fiber_velocity"][i] for i in seg), "fiber_velocity_max": max(col["fiber_velocity"][i] for i in seg),
                       "activation_max": max(col["activation"][i] for i in seg)})
    return {"tendon_force_initial": f[0], "tendon_force_final": f[-1], "activation_final": col["activation"][-1],
            "fiber_length_final": col["fiber_length"][-1], "per_cycle": cycles}


def make_case(case, quick):
    name = case["case"]
    t0 = time.perf_counter()
    model, state, muscle, coord = build(case)
    init = sample(model, osim.State(state), muscle)
    names = model.getStateVariableNames()
    initial_state = {names.get(i): model.getStateVariableValue(state, names.get(i)) for i in range(names.getSize())}

    # the equilibrium against the path speed: the same fibre length for a free coordinate at several speeds
    free_model, free_state, free_muscle, free_coord = build(case, prescribed=False)
    eq_speeds = []
    for v in (0.0, sine_speed(0.0), 1.0, -1.0):
        s = osim.State(free_state)
        free_coord.setValue(s, sine_value(0.0))
        free_coord.setSpeedValue(s, v)
        free_muscle.setActivation(s, INITIAL_ACTIVATION)
        free_muscle.setFiberLength(s, MUSCLE["optimal_fiber_length"])
        free_model.equilibrateMuscles(s)
        free_model.realizeVelocity(s)
        eq_speeds.append({"path_speed": free_muscle.getLengtheningSpeed(s), "fiber_length": free_muscle.getFiberLength(s)})
    s = osim.State(state)
    muscle.computeFiberEquilibrium(s, True)
    static_lf = muscle.getFiberLength(s)
    uses_speed = not (all(e["fiber_length"] == init[IDX["fiber_length"]] for e in eq_speeds) and static_lf == init[IDX["fiber_length"]])
    da0 = model.getStateVariableDerivativeValue(state, "/forceset/muscle/activation")
    print(f"{name}: l_MT(0) = {init[1]!r} m, v_MT(0) = {init[2]!r} m/s; equilibrium l_f = {init[4]!r} m ({init[4] / MUSCLE['optimal_fiber_length']:.6f} l_opt), "
          f"v_f = {init[5]:.3e} m/s, F_T = {init[3]!r} N; uses the path speed: {uses_speed}; da/dt(0) = {da0!r}", flush=True)

    acc = 1e-6 if quick else ACCURACY
    rows, raw, checks = run_grid(case, acc)
    onset = rising_edges_report(case, rows, raw)
    W = work_per_cycle(rows, STEPS_PER_S)
    print(f"{name}: acc {acc:g}: |x − sine| ≤ {checks['max_abs_coordinate_minus_sine']:.1e} m, |ẋ − sine'| ≤ {checks['max_abs_coordinate_speed_minus_sine_derivative']:.1e} m/s, "
          f"|l_MT − x| ≤ {checks['max_abs_musculotendon_length_minus_coordinate']:.1e}, |v_MT − ẋ| ≤ {checks['max_abs_musculotendon_velocity_minus_coordinate_speed']:.1e}, "
          f"|u − intended| ≤ {checks['max_abs_excitation_minus_intended_off_edges']:.1e}, |ȧ − formula| ≤ {checks['max_abs_activation_rate_minus_formula']:.1e}, "
          f"min a = {checks['min_activation']!r}, min a state = {checks['min_activation_state']!r}, min u = {checks['min_excitation']!r}")
    print(f"{name}: excitation at the edge rows: {[(e['t'], e['excitation']) for e in checks['excitation_at_edge_rows']]}")
    print(f"{name}: rising edges (t, a_state, onset delay ms): {[(e['t_edge'], round(e['activation_state_at_edge'], 9), round(e['onset_delay_s'] * 1e3, 6)) for e in onset['edges']]}")
    print(f"{name}: net work per cycle (Simpson, 0.5 ms) = {[f'{w:+.9f}' for w in W]} J", flush=True)
    if quick:
        return
    rows_check, _, _ = run_grid(case, CHECK_ACCURACY)
    rows_fine, _, _ = run_grid(case, FINE_ACCURACY)
    diffs = {c: max(abs(a[i] - b[i]) for a, b in zip(rows, rows_check)) for i, c in enumerate(COLUMNS) if c != "time"}
    diffs_fine = {c: max(abs(a[i] - b[i]) for a, b in zip(rows, rows_fine)) for i, c in enumerate(COLUMNS) if c != "time"}
    print(f"{name}: |ΔF_T| acc 1e-8 vs 1e-10 = {diffs['tendon_force']:.2e} N; 1e-12 vs 1e-10 = {diffs_fine['tendon_force']:.2e} N")
    rows_05, _, checks_05 = run_grid(case, ACCURACY, FINE_STEPS_PER_S)
    W_05 = work_per_cycle(rows_05, FINE_STEPS_PER_S)
    W_05_sub = work_per_cycle(rows_05, FINE_STEPS_PER_S, stride=FINE_STEPS_PER_S // STEPS_PER_S)
    W_check, W_fine = work_per_cycle(rows_check, STEPS_PER_S), work_per_cycle(rows_fine, STEPS_PER_S)
    quad = quadrature_convergence(rows_05)
    grid_match = max(abs(a[IDX["tendon_force"]] - b[IDX["tendon_force"]]) for a, b in zip(rows, rows_05[::FINE_STEPS_PER_S // STEPS_PER_S]))
    print(f"{name}: W 0.05 ms grid = {[f'{w:+.9f}' for w in W_05]} J; Δ(0.5 − 0.05) = {[f'{a - b:+.1e}' for a, b in zip(W, W_05)]} J; "
          f"max |ΔF_T| on common points {grid_match:.1e} N; W(0.1 ms) − W(0.05 ms) = {[f'{d:+.1e}' for d in quad['minus_0p05ms_value_J'][1]]} J", flush=True)
    steps = {"steps_single_call_integrate_acc1e-10": single_call_steps(case, ACCURACY),
             "steps_single_call_integrate_acc1e-8": single_call_steps(case, CHECK_ACCURACY)}

    f = SINE["frequency"]
    work = {
        "definition": "W_k = −∮ F_T dl_MT = −∫_{kT}^{(k+1)T} F_T·v_MT dt over cycle k = 0, 1, 2 (T = 0.5 s); positive = the muscle did net work on the apparatus (a counter-clockwise loop in the (l_MT, F_T) plane is negative work)",
        "method": "composite Simpson's rule of F_T·v_MT (OpenSim's tendon force and lengthening speed) over 1000 (0.5 ms grid) or 10000 (0.05 ms grid) intervals per cycle; every excitation edge (a kink of F_T) falls on a panel boundary of both",
        "net_work_per_cycle_J": W,
        "average_power_per_cycle_W": [w * f for w in W],
        "net_work_per_cycle_J_0p05ms_run": W_05,
        "average_power_per_cycle_W_0p05ms_run": [w * f for w in W_05],
        "difference_0p5ms_minus_0p05ms_J": [a - b for a, b in zip(W, W_05)],
        "net_work_per_cycle_J_0p05ms_run_every_10th_point": W_05_sub,
        "difference_0p05ms_run_every_10th_minus_all_J": [a - b for a, b in zip(W_05_sub, W_05)],
        "difference_0p5ms_run_minus_0p05ms_run_every_10th_J": [a - b for a, b in zip(W, W_05_sub)],
        "note_differences": "0.5 ms − 0.05 ms = quadrature error of the 0.5 ms Simpson sum + the effect of the other stopping points on the integration; the 0.05 ms run subsampled to 0.5 ms separates them",
        "quadrature_convergence_0p05ms_run": quad,
        "net_work_per_cycle_J_acc1e-8": W_check,
        "net_work_per_cycle_J_acc1e-12": W_fine,
        "split_by_half_cycle_J": work_split(rows, STEPS_PER_S),
        "split_note": "the same integral over the shortening half [kT+T/4, kT+3T/4] and the lengthening halves [kT, kT+T/4] ∪ [kT+3T/4, (k+1)T] (0.5 ms Simpson)",
    }

    meta = {
        "case": name,
        "description": case["description"],
        "opensim_version": osim.GetVersionAndDate(),
        "generated_by": "tools/opensim-workloop/make_references.py",
        "scenario": {"musculotendon_length_mean": SINE["mean"], "musculotendon_length_amplitude": SINE["amplitude"], "frequency": SINE["frequency"],
                     "phase": SINE["phase"], "t_on": case["t_on"], "pulse_period": PULSES["period"], "pulse_width": PULSES["width"],
                     "pulse_count": PULSES["count"], "excitation_high": PULSES["high"], "excitation_low": PULSES["low"], "t_end": T_END,
                     "initial_activation": INITIAL_ACTIVATION},
        "model": {
            "gravity": [0.0, 0.0, 0.0],
            "joint": "SliderJoint 'slider' ground→sled, both frames at the origins with no rotation; coordinate 'x' = translation along ground x",
            "coordinate": {"range": [-COORD_RANGE, COORD_RANGE], "clamped": False, "locked": False, "prescribed": True,
                           "enforcement": "OpenSim enforces a prescribed coordinate as a constraint q = f(t) on an integrated q (projected to the constraint tolerance)"},
            "sled_body": {"name": "sled", "mass": SLED_MASS, "mass_center": [0.0, 0.0, 0.0], "inertia_about_com": [SLED_INERTIA] * 3 + [0.0] * 3,
                          "note": "irrelevant: its motion is prescribed"},
            "path": {"origin": {"frame": "ground", "location": [0.0, 0.0, 0.0]}, "insertion": {"frame": "sled", "location": [0.0, 0.0, 0.0]},
                     "length": "l_MT = |x| = x (x > 0 throughout)"},
        },
        "functions": functions_report(model, case),
        "muscle_requested": MUSCLE,
        "muscle": properties(muscle),
        "muscle_derived": {"minimum_fiber_length": muscle.getMinimumFiberLength(), "minimum_fiber_length_along_tendon": muscle.getMinimumFiberLengthAlongTendon(),
                           "min_control": muscle.getMinControl(), "max_control": muscle.getMaxControl()},
        "curves": curves_report(muscle),
        "excitation_and_activation_clamping": {
            "observed": (f"The excitation OpenSim applies (muscle.getExcitation, = the controller's value) is exactly {checks['min_excitation']!r} between pulses: "
                         f"it is NOT clamped to min_control = {muscle.getMinControl()!r} (nor to minimum_activation). The activation rate uses that u "
                         f"(clamped to [0, 1] only) and the activation STATE clamped to [a_min, 1]: da/dt = (u − clamp(a_state, a_min, 1))/τ with "
                         f"τ = τ_a(0.5 + 1.5a) when u > a, τ_d/(0.5 + 1.5a) otherwise (matches along the run to {checks['max_abs_activation_rate_minus_formula']:.1e} 1/s). "
                         f"So at a = a_min and u = 0 the rate is {da0!r} 1/s, not 0: the raw state keeps falling below a_min between pulses "
                         f"(minimum {checks['min_activation_state']!r}), while muscle.getActivation (the CSV's activation column, and what the force uses) "
                         f"reports clamp(state, a_min, 1) and never goes below {checks['min_activation']!r} (the active fibre force / (F0·fL·fV) equals it to "
                         f"{checks['max_abs_activation_in_active_force_minus_reported']:.1e}). At each rising edge the state climbs back to a_min "
                         f"at {onset['rate_while_state_below_minimum']!r} 1/s before the reported activation rises: an onset delay (see onset_delay)."),
            "activation_rate_at_t0": da0,
            "min_activation_reported_along_run": checks["min_activation"],
            "min_activation_state_along_run": checks["min_activation_state"],
            "min_excitation_along_run": checks["min_excitation"],
            "activation_column": "muscle.getActivation = clamp(activation state, minimum_activation, 1)",
        },
        "onset_delay": onset,
        "initial_state": initial_state,
        "equilibrium": {
            "method": "coordinate at its prescribed t = 0 value 0.3 m and speed amplitude·omega = 0.1257 m/s, activation = 0.01, then model.equilibrateMuscles(state)",
            "uses_path_speed": uses_speed,
            "observed": ("OpenSim's equilibrium is the static one: the fibre length is bit-identical to computeFiberEquilibrium(s, solveStaticEquilibrium=True) "
                         "and to a free slider at path speeds 0, 0.1257, +1 and −1 m/s. The fibre velocity that follows is ~0, so at t = 0 the tendon takes "
                         "all of the path's lengthening speed"),
            "fiber_length_static_equilibrium_call": static_lf,
            "free_slider_check": eq_speeds,
            "musculotendon_length": init[IDX["musculotendon_length"]], "musculotendon_velocity": init[IDX["musculotendon_velocity"]],
            "fiber_length": init[IDX["fiber_length"]], "norm_fiber_length": init[IDX["fiber_length"]] / MUSCLE["optimal_fiber_length"],
            "fiber_velocity": init[IDX["fiber_velocity"]], "tendon_force": init[IDX["tendon_force"]],
            "tendon_length": init[IDX["musculotendon_length"]] - init[IDX["fiber_length"]], "activation": init[IDX["activation"]],
            "excitation": init[IDX["excitation"]],
        },
        "integrator": {"method": "RungeKuttaMerson (Manager default)", "accuracy": ACCURACY, "constraint_tolerance": CONSTRAINT_TOLERANCE,
                       "min_max_step": "OpenSim Manager defaults",
                       "output": "uniform grid dt = 0.0005 s via repeated Manager.integrate(i/2000)", "dt": 1.0 / STEPS_PER_S, "t_end": T_END,
                       "rows": len(rows), "states_recorded_grid_run": checks["states_recorded"], **steps,
                       "work_check_run": {"dt": 1.0 / FINE_STEPS_PER_S, "rows": len(rows_05), "accuracy": ACCURACY,
                                          "max_abs_tendon_force_diff_vs_reference_on_common_points": grid_match}},
        "work": work,
        "self_consistency": {"note": "max |column(acc) − column(acc 1e-10)| on the grid, same constraint tolerance. acc 1e-8 is the requested (pessimistic) estimate of the reference's own error; acc 1e-12 is a closer one",
                             "max_abs_diff_acc1e-8_vs_1e-10": diffs,
                             "max_abs_diff_acc1e-12_vs_1e-10": diffs_fine},
        "checks": {**{k: v for k, v in checks.items() if k != "states_recorded"},
                   "work_check_run_max_abs_coordinate_minus_sine": checks_05["max_abs_coordinate_minus_sine"],
                   "note": "x, ẋ: OpenSim's coordinate value and speed against offset + amplitude·sin(omega t + phase) and its derivative in double precision; "
                           "l_MT and v_MT are muscle.getLength and getLengtheningSpeed; the intended excitation is 1 on [t_on + kT, t_on + kT + w)"},
        "key_numbers": key_numbers(rows),
        "columns": COLUMNS,
        "units": UNITS,
        "signs": {"musculotendon_velocity": "dl_MT/dt, positive when lengthening (OpenSim's getLengtheningSpeed)",
                  "fiber_velocity": "positive when lengthening (OpenSim's sign)",
                  "excitation": "the controller's value as OpenSim applies it (muscle.getExcitation); 0 (not 0.01) between pulses; at the edge rows see functions.excitation.edges"},
    }
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / f"{name}.csv", "w") as fh:
        fh.write(",".join(COLUMNS) + "\n")
        for r in rows:
            fh.write(",".join(repr(float(x)) for x in r) + "\n")
    (OUT / f"{name}.json").write_text(json.dumps(meta, indent=2, ensure_ascii=False) + "\n")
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
