//! Muscles read from real OpenSim model files (`tests/data/osim/`, see the README there):
//! the reader against what OpenSim 4.6 makes of every muscle, runs against OpenSim 4.6 runs of
//! nine of their Millard muscles (`tests/data/opensim/osim/`, made by
//! `tools/opensim-osim/make_references.py`), the .sto writer, and files hillsim refuses.
//!
//! Agreement required (the .osim issue): over the whole 0.5 s run, |ΔF_T| ≤ 1e-5·F0 and
//! |Δl_fiber| ≤ 1e-6·l_opt, and the start (fiber length, path length) within 1e-6·l_opt of
//! OpenSim's equilibrium.
#![cfg(not(target_arch = "wasm32"))]

mod common;
use common::*;
use hillsim::muscles::millard::musculotendon::minimum_fiber_length;
use hillsim::osim;
use hillsim::scenario::{Integrator, Model, Scenario};
use serde_json::Value;

fn model_text(file: &str) -> String {
    std::fs::read_to_string(data_path(&format!("osim/{file}"))).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn json(relative: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(data_path(relative)).unwrap_or_else(|e| panic!("{relative}: {e}"))).unwrap()
}

const RAJAGOPAL: &str = "Rajagopal2015.osim";
const GAIT2392: &str = "gait2392_millard2012muscle.osim";

// ---- the reader against OpenSim ----------------------------------------------------------

#[test]
fn every_muscle_of_both_files_reads_as_opensim_uses_it() {
    let reference = json("opensim/osim/properties.json");
    for file in [RAJAGOPAL, GAIT2392] {
        let listing = osim::read(&model_text(file)).unwrap();
        let theirs = reference["files"][file]["muscles"].as_object().unwrap();
        assert_eq!(listing.model_name, reference["files"][file]["model_name"].as_str().unwrap());
        assert_eq!(listing.muscles.len(), theirs.len(), "{file}: muscles");
        assert!(listing.muscles.iter().all(|m| m.supported), "{file}: {:?}", listing.muscles.iter().find(|m| !m.supported));
        for muscle in &listing.muscles {
            let o = &theirs[&muscle.name];
            let m = muscle.millard().unwrap();
            let p = &m.params;
            let what = |field: &str| format!("{file} {} {field}", muscle.name);
            let same = |field: &str, ours: f64, theirs: &Value| {
                let theirs = theirs.as_f64().unwrap_or_else(|| panic!("{}: not a number", what(field)));
                // read from the same decimal text, or computed the same way: the same double
                assert!((ours - theirs).abs() <= 1e-15 * theirs.abs(), "{}: ours {ours:?}, OpenSim's {theirs:?}", what(field));
            };
            for (field, ours) in [
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
                ("fiber_damping", p.fiber_damping),
                ("activation_time_constant", p.tau_act),
                ("deactivation_time_constant", p.tau_deact),
                ("minimum_activation", p.minimum_activation),
                ("maximum_pennation_angle", p.maximum_pennation_angle),
                ("minimum_fiber_length", minimum_fiber_length(p)),
            ] {
                same(field, ours, &o[field]);
            }
            assert_eq!(p.rigid_tendon, o["ignore_tendon_compliance"].as_bool().unwrap(), "{}", what("ignore_tendon_compliance"));
            assert_eq!(p.ignore_activation_dynamics, o["ignore_activation_dynamics"].as_bool().unwrap(), "{}", what("ignore_activation_dynamics"));
            // the start: OpenSim's default activation, clamped into [a_min, 1] as setActivation does
            let default_activation = o["default_activation"].as_f64().unwrap();
            same("default_activation", m.initial_activation, &Value::from(default_activation.max(p.minimum_activation).min(1.0)));
            // the curves as the muscle uses them (its changes for its formulation applied)
            let c = p.curve_params().in_muscle(p.curve_mode());
            let (a, v, f, t) = (&c.active_force_length, &c.force_velocity, &c.fiber_force_length, &c.tendon_force_length);
            let (ka, kv, kf, kt) = (&o["ActiveForceLengthCurve"], &o["ForceVelocityCurve"], &o["FiberForceLengthCurve"], &o["TendonForceLengthCurve"]);
            let (f_low, f_iso, f_curviness) = f.in_use();
            let (t_iso, t_toe, t_curviness) = t.in_use();
            for (field, ours, theirs) in [
                ("ActiveForceLengthCurve/min_norm_active_fiber_length", a.min_norm_active_fiber_length, &ka["min_norm_active_fiber_length"]),
                ("ActiveForceLengthCurve/transition_norm_fiber_length", a.transition_norm_fiber_length, &ka["transition_norm_fiber_length"]),
                ("ActiveForceLengthCurve/max_norm_active_fiber_length", a.max_norm_active_fiber_length, &ka["max_norm_active_fiber_length"]),
                ("ActiveForceLengthCurve/shallow_ascending_slope", a.shallow_ascending_slope, &ka["shallow_ascending_slope"]),
                ("ActiveForceLengthCurve/minimum_value", a.minimum_value, &ka["minimum_value"]),
                ("ForceVelocityCurve/concentric_slope_at_vmax", v.concentric_slope_at_vmax, &kv["concentric_slope_at_vmax"]),
                ("ForceVelocityCurve/concentric_slope_near_vmax", v.concentric_slope_near_vmax, &kv["concentric_slope_near_vmax"]),
                ("ForceVelocityCurve/isometric_slope", v.isometric_slope, &kv["isometric_slope"]),
                ("ForceVelocityCurve/eccentric_slope_at_vmax", v.eccentric_slope_at_vmax, &kv["eccentric_slope_at_vmax"]),
                ("ForceVelocityCurve/eccentric_slope_near_vmax", v.eccentric_slope_near_vmax, &kv["eccentric_slope_near_vmax"]),
                ("ForceVelocityCurve/max_eccentric_velocity_force_multiplier", v.max_eccentric_velocity_force_multiplier, &kv["max_eccentric_velocity_force_multiplier"]),
                ("ForceVelocityCurve/concentric_curviness", v.concentric_curviness, &kv["concentric_curviness"]),
                ("ForceVelocityCurve/eccentric_curviness", v.eccentric_curviness, &kv["eccentric_curviness"]),
                ("FiberForceLengthCurve/strain_at_zero_force", f.strain_at_zero_force, &kf["strain_at_zero_force"]),
                ("FiberForceLengthCurve/strain_at_one_norm_force", f.strain_at_one_norm_force, &kf["strain_at_one_norm_force"]),
                ("FiberForceLengthCurve/stiffness_at_low_force", f_low, &kf["stiffness_at_low_force_in_use"]),
                ("FiberForceLengthCurve/stiffness_at_one_norm_force", f_iso, &kf["stiffness_at_one_norm_force_in_use"]),
                ("FiberForceLengthCurve/curviness", f_curviness, &kf["curviness_in_use"]),
                ("TendonForceLengthCurve/strain_at_one_norm_force", t.strain_at_one_norm_force, &kt["strain_at_one_norm_force"]),
                ("TendonForceLengthCurve/stiffness_at_one_norm_force", t_iso, &kt["stiffness_at_one_norm_force_in_use"]),
                ("TendonForceLengthCurve/norm_force_at_toe_end", t_toe, &kt["norm_force_at_toe_end_in_use"]),
                ("TendonForceLengthCurve/curviness", t_curviness, &kt["curviness_in_use"]),
            ] {
                same(field, ours, theirs);
            }
        }
        eprintln!("{file}: {} muscles, every property as OpenSim 4.6 uses it", listing.muscles.len());
    }
}

// ---- runs against OpenSim -------------------------------------------------------------------

/// The reference cases: (case, file, muscle, --set overrides for what the file lacks).
const CASES: [(&str, &str, &str, &[&str]); 9] = [
    ("rajagopal_soleus_r", RAJAGOPAL, "soleus_r", &[]),
    ("rajagopal_tibant_r_undamped", RAJAGOPAL, "tibant_r", &["fiber_damping=0"]),
    ("rajagopal_glmax1_r", RAJAGOPAL, "glmax1_r", &[]),
    ("rajagopal_glmin2_r_undamped", RAJAGOPAL, "glmin2_r", &["fiber_damping=0"]),
    ("gait2392_bifemlh_r", GAIT2392, "bifemlh_r", &[]),
    ("gait2392_med_gas_r_undamped", GAIT2392, "med_gas_r", &["fiber_damping=0"]),
    ("gait2392_add_brev_r_rigid", GAIT2392, "add_brev_r", &["rigid_tendon=true"]),
    ("gait2392_glut_max2_r", GAIT2392, "glut_max2_r", &[]),
    (
        "gait2392_glut_max2_r_no_activation_dynamics",
        GAIT2392,
        "glut_max2_r",
        &["model.ignore_activation_dynamics=true", r#"model.excitation={"type":"ramp","t_start":0,"t_stop":0.1,"from":0.01,"to":1}"#],
    ),
];

struct Agreement {
    case: String,
    f0: f64,
    l_opt: f64,
    force: f64,
    fiber: f64,
    start_fiber: f64,
    start_path: f64,
    steps: u64,
}

fn agree(case: &str, file: &str, muscle: &str, sets: &[&str], system: &str) -> Agreement {
    let name = format!("{case}_{system}");
    let meta = json(&format!("opensim/osim/{name}.json"));
    let reference = read_csv(&format!("opensim/osim/{name}.csv"));
    let preset = if system == "suspended" { Some("millard-suspended") } else { None };
    let mut sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    if system == "suspended" {
        sets.push(format!("mass={}", meta["setup"]["mass"].as_f64().unwrap()));
        sets.push(format!("gravity={}", meta["setup"]["gravity"].as_f64().unwrap()));
    }
    let mut scenario = osim::scenario(&model_text(file), muscle, preset).unwrap().with_overrides(&sets).unwrap_or_else(|e| panic!("{name}: {e}"));
    scenario.integrator = Integrator::Dopri45 { tolerance: 1e-10, max_step: None };
    let Model::Millard(m) = &scenario.model else { unreachable!() };
    let (f0, l_opt) = (m.params.max_isometric_force, m.params.optimal_fiber_length);
    let run = hillsim::simulate(&scenario).unwrap_or_else(|e| panic!("{name}: {e}"));
    let time = run.column("time").unwrap();
    assert_eq!(time.len(), reference["time"].len(), "{name}: sample count");
    assert!(max_abs_diff(time, &reference["time"]) < 1e-9, "{name}: sample times differ");
    let fiber = run.column("muscle_length").unwrap();
    let path = run.column("musculotendon_length").unwrap();
    Agreement {
        case: name,
        f0,
        l_opt,
        force: max_abs_diff(run.column("tendon_force").unwrap(), &reference["tendon_force"]),
        fiber: max_abs_diff(fiber, &reference["fiber_length"]),
        start_fiber: (fiber[0] - reference["fiber_length"][0]).abs(),
        start_path: (path[0] - reference["musculotendon_length"][0]).abs(),
        steps: run.summary.integrator_stats.accepted_steps as u64,
    }
}

#[test]
fn muscles_read_from_model_files_agree_with_opensim() {
    let mut rows = Vec::new();
    for (case, file, muscle, sets) in CASES {
        for system in ["isometric", "suspended"] {
            rows.push(agree(case, file, muscle, sets, system));
        }
    }
    eprintln!("| case | F0 [N] | l_opt [m] | max \\|ΔF_T\\| | / F0 (≤ 1e-5) | max \\|Δl_fiber\\| | / l_opt (≤ 1e-6) | start \\|Δl_fiber\\|, \\|Δl_MT\\| / l_opt | steps |");
    eprintln!("|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        eprintln!(
            "| {} | {} | {} | {:.1e} N | {:.1e} | {:.1e} m | {:.1e} | {:.1e}, {:.1e} | {} |",
            r.case,
            hillsim::schema::format_number(hillsim::schema::round_to_digits(r.f0, 6)),
            r.l_opt,
            r.force,
            r.force / r.f0,
            r.fiber,
            r.fiber / r.l_opt,
            r.start_fiber / r.l_opt,
            r.start_path / r.l_opt,
            r.steps
        );
    }
    for r in &rows {
        assert!(r.force <= 1e-5 * r.f0, "{}: tendon force differs by {} N = {:.2e} F0", r.case, r.force, r.force / r.f0);
        assert!(r.fiber <= 1e-6 * r.l_opt, "{}: fiber length differs by {} m = {:.2e} l_opt", r.case, r.fiber, r.fiber / r.l_opt);
        assert!(r.start_fiber <= 1e-6 * r.l_opt && r.start_path <= 1e-6 * r.l_opt, "{}: the start differs from OpenSim's equilibrium", r.case);
    }
}

// ---- the .sto writer ------------------------------------------------------------------------

#[test]
fn a_run_written_as_sto_reads_back() {
    let scenario = osim::scenario(&model_text(RAJAGOPAL), "soleus_r", Some("millard-suspended")).unwrap().with_overrides(&["mass=300", "t_end=0.05"]).unwrap();
    let run = hillsim::simulate(&scenario).unwrap();
    let text = run.to_sto(&scenario.name);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(scenario.name.as_str()));
    assert_eq!(lines.next(), Some("version=1"));
    assert_eq!(lines.next(), Some(format!("nRows={}", run.rows()).as_str()));
    assert_eq!(lines.next(), Some(format!("nColumns={}", run.columns.len()).as_str()));
    assert_eq!(lines.next(), Some("inDegrees=no"));
    let mut units = Vec::new();
    for line in lines.by_ref() {
        if line == "endheader" {
            break;
        }
        let (key, unit) = line.split_once('=').unwrap_or_else(|| panic!("header line {line:?}"));
        units.push((key.strip_prefix("units.").unwrap_or_else(|| panic!("header key {key}")).to_string(), unit.to_string()));
    }
    let labels: Vec<&str> = lines.next().unwrap().split('\t').collect();
    assert_eq!(labels.len(), run.columns.len());
    assert_eq!(labels[0], "time");
    // OpenSim's names where OpenSim has the output
    for name in ["fiber_length", "fiber_force", "fiber_velocity", "tendon_force", "tendon_length", "activation", "excitation", "normalized_fiber_length", "pennation_angle", "mass_position"] {
        assert!(labels.contains(&name), "{name} in {labels:?}");
    }
    for gone in ["muscle_length", "muscle_force", "muscle_velocity", "norm_muscle_length"] {
        assert!(!labels.contains(&gone), "{gone} in {labels:?}");
    }
    assert!(labels.contains(&"norm_muscle_velocity"), "v/l_opt is not OpenSim's normalized_fiber_velocity: it keeps its name");
    // a unit line per column, in column order
    assert_eq!(units.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>(), labels);
    assert_eq!(units.iter().find(|(k, _)| k == "tendon_force").unwrap().1, "N");
    assert_eq!(units.iter().find(|(k, _)| k == "time").unwrap().1, "s");
    // every number reads back to the run's, with OpenSim's sign for the fiber velocity
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), run.rows());
    for (c, column) in run.columns.iter().enumerate() {
        let sign = if column.name == "muscle_velocity" { -1.0 } else { 1.0 };
        for (r, row) in rows.iter().enumerate() {
            assert_eq!(row[c].to_bits(), (sign * run.column_data(c)[r]).to_bits(), "{} row {r}", column.name);
        }
    }
}

#[test]
fn the_cli_lists_a_file_and_prints_its_muscles_scenario() {
    let exe = env!("CARGO_BIN_EXE_hillsim");
    let file = data_path(&format!("osim/{GAIT2392}"));
    let out = std::process::Command::new(exe).arg("osim").arg(&file).output().unwrap();
    assert!(out.status.success());
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.starts_with("model \"3DGaitModel2392\", version 40000: 92 muscles, 92 supported"), "{table}");
    let soleus = table.lines().find(|l| l.starts_with("soleus_r ")).unwrap();
    for part in ["Millard2012EquilibriumMuscle", "3549", "0.05", "0.25", "0.4363", "0.1", "elastic", "yes"] {
        assert!(soleus.contains(part), "{part} in {soleus}");
    }
    // the scenario `run` takes, with its muscle and the default isometric system
    let out = std::process::Command::new(exe).args(["scenario", "--osim"]).arg(&file).args(["--muscle", "soleus_r", "--set", "t_end=0.01"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let scenario = Scenario::from_json(&String::from_utf8(out.stdout).unwrap()).unwrap();
    let Model::Millard(m) = &scenario.model else { panic!("not Millard") };
    assert_eq!(m.params.max_isometric_force, 3549.0);
    assert_eq!(m.initial_activation, 0.05, "gait2392 gives no default_activation: OpenSim's 0.05");
    let expected = m.params.optimal_fiber_length * m.params.pennation_angle_at_optimal.cos() + m.params.tendon_slack_length;
    assert_eq!(scenario.system, hillsim::scenario::System::Isometric { musculotendon_length: Some(expected) });
    assert!(hillsim::simulate(&scenario).is_ok());
    // a muscle that is not there: exit code 2 and a message naming it
    let out = std::process::Command::new(exe).args(["scenario", "--osim"]).arg(&file).args(["--muscle", "soleus"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("\"soleus\": no muscle of that name in the file"), "{}", String::from_utf8_lossy(&out.stderr));
    // sto from `run`
    let scenario_file = std::env::temp_dir().join(format!("hillsim-osim-test-{}.json", std::process::id()));
    std::fs::write(&scenario_file, scenario.to_json()).unwrap();
    let out = std::process::Command::new(exe).arg("run").arg(&scenario_file).args(["--format", "sto"]).output().unwrap();
    let _ = std::fs::remove_file(&scenario_file);
    assert!(out.status.success());
    let sto = String::from_utf8(out.stdout).unwrap();
    assert!(sto.starts_with("soleus_r (3DGaitModel2392)\nversion=1\n"), "{}", &sto[..80]);
}

// ---- the page's names and OpenSim's ---------------------------------------------------------

#[test]
fn opensim_names_of_hillsim_fields_are_the_same_fields() {
    let base = Scenario::preset("millard-isometric").unwrap();
    let ours = base.with_overrides(&["tau_act=0.02", "rigid_tendon=true", "model.tendon_strain_at_one_norm_force=0.06"]).unwrap();
    let theirs = base
        .with_overrides(&["model.activation_time_constant=0.02", "model.ignore_tendon_compliance=true", "model.tendon_force_length_curve.strain_at_one_norm_force=0.06"])
        .unwrap();
    assert_eq!(ours, theirs);
    // in a scenario file: OpenSim's name instead of hillsim's, and both refused
    let mut value = base.to_value();
    let model = value["model"].as_object_mut().unwrap();
    let tau = model.remove("tau_act").unwrap();
    model.insert("activation_time_constant".into(), tau);
    assert_eq!(Scenario::from_value(&value).unwrap(), base);
    value["model"]["tau_act"] = Value::from(0.01);
    let error = Scenario::from_value(&value).unwrap_err().to_string();
    assert!(error.contains("model.activation_time_constant") && error.contains("must not be given with model.tau_act"), "{error}");
}

#[test]
fn without_activation_dynamics_the_activation_is_the_excitation() {
    let base = Scenario::preset("millard-isometric").unwrap();
    let s = base.with_overrides(&["model.ignore_activation_dynamics=true", r#"model.excitation={"type":"ramp","t_start":0,"t_stop":0.1,"from":0,"to":1}"#]).unwrap();
    let run = hillsim::simulate(&s).unwrap();
    let (u, a) = (run.column("excitation").unwrap(), run.column("activation").unwrap());
    for (u, a) in u.iter().zip(a) {
        assert_eq!(*a, u.clamp(0.01, 1.0));
    }
}

// ---- files hillsim refuses --------------------------------------------------------------------

/// Rajagopal's soleus_r element changed by `edit`, in the whole file.
fn with_soleus(edit: impl Fn(&str) -> String) -> String {
    let text = model_text(RAJAGOPAL);
    let start = text.find("<Millard2012EquilibriumMuscle name=\"soleus_r\">").unwrap();
    let end = start + text[start..].find("</Millard2012EquilibriumMuscle>").unwrap();
    format!("{}{}{}", &text[..start], edit(&text[start..end]), &text[end..])
}

fn soleus_error(edit: impl Fn(&str) -> String) -> String {
    let text = with_soleus(edit);
    // listed, as not supported, with the reason ...
    let listing = osim::read(&text).unwrap();
    let soleus = listing.muscle("soleus_r").unwrap();
    assert!(!soleus.supported, "accepted: {:?}", soleus.properties);
    // ... and refused as a scenario with that message
    let error = osim::scenario(&text, "soleus_r", None).unwrap_err();
    assert_eq!(Some(error.to_string()), soleus.error);
    error.to_string()
}

fn set(tag: &'static str, value: &'static str) -> impl Fn(&str) -> String {
    move |m: &str| {
        let open = format!("<{tag}>");
        let start = m.find(&open).unwrap_or_else(|| panic!("no {tag}")) + open.len();
        let end = start + m[start..].find('<').unwrap();
        format!("{}{value}{}", &m[..start], &m[end..])
    }
}

#[test]
fn bad_files_are_refused_with_the_muscle_and_the_property() {
    let cases: Vec<(&str, String, &str)> = vec![
        ("not a number", soleus_error(set("optimal_fiber_length", "abc")), "soleus_r/optimal_fiber_length: \"abc\" is not a number"),
        ("a decimal comma", soleus_error(set("fiber_damping", "0,2")), "soleus_r/fiber_damping: \"0,2\" is not a number"),
        ("two numbers", soleus_error(set("fiber_damping", "0.1 0.2")), "soleus_r/fiber_damping: \"0.1 0.2\" is not a number"),
        ("empty", soleus_error(set("tendon_slack_length", "")), "soleus_r/tendon_slack_length: is empty"),
        ("not finite", soleus_error(set("max_isometric_force", "Inf")), "soleus_r/max_isometric_force: \"Inf\" is not a finite number"),
        ("out of range", soleus_error(set("fiber_damping", "-1")), "soleus_r/fiber_damping: -1 is not allowed: must be a finite number in [0, 10]"),
        ("out of range, a curve's", soleus_error(set("minimum_value", "-0.1")), "soleus_r/ActiveForceLengthCurve/minimum_value: -0.1 is not allowed"),
        ("a curve OpenSim cannot build", soleus_error(set("shallow_ascending_slope", "5")), "soleus_r/ActiveForceLengthCurve/shallow_ascending_slope: 5 is not allowed: must be in [0, (1 − minimum_value)/(1 − transition_norm_fiber_length))"),
        ("an S-shaped corner", soleus_error(set("isometric_slope", "1.01")), "soleus_r/ForceVelocityCurve/isometric_slope: 1.01 is not allowed: gives an S-shaped segment"),
        ("hillsim's name for OpenSim's field", soleus_error(set("max_eccentric_velocity_force_multiplier", "5")), "soleus_r/ForceVelocityCurve/max_eccentric_velocity_force_multiplier: 5 is not allowed: must be a finite number in [1.05, 3]"),
        (
            "an optional set given in part",
            soleus_error(|m| m.replace("<strain_at_one_norm_force>0.7</strain_at_one_norm_force>", "<strain_at_one_norm_force>0.7</strain_at_one_norm_force><curviness>0.5</curviness>")),
            "soleus_r/FiberForceLengthCurve/curviness: is given without all of stiffness_at_low_force, stiffness_at_one_norm_force and curviness",
        ),
        ("not a boolean", soleus_error(set("ignore_tendon_compliance", "yes")), "soleus_r/ignore_tendon_compliance: \"yes\" is not true or false"),
        ("a minimum control below the minimum activation", soleus_error(set("minimum_activation", "0.05")), "soleus_r/min_control: 0.01 is below minimum_activation = 0.05"),
        ("undamped at zero activation", soleus_error(|m| set("minimum_activation", "0")(&set("fiber_damping", "0")(m))), "soleus_r/minimum_activation: 0 is not allowed: must be at least 0.01 when fiber_damping is 0"),
        ("pennation past its maximum", soleus_error(set("pennation_angle_at_optimal", "1.5")), "soleus_r/pennation_angle_at_optimal: 1.5 rad is not allowed: must be a finite number in [0, 1.4706289056333368) rad"),
    ];
    for (what, error, expected) in &cases {
        assert!(error.contains(expected), "{what}: {error:?} does not contain {expected:?}");
    }
    eprintln!("{} bad-muscle cases refused", cases.len());

    // a property the muscle does not give comes from the file's <defaults>, as in OpenSim
    // (Rajagopal's default Millard muscle has max_isometric_force 546); one that neither gives is
    // missing (OpenSim would take 1000 N without a word)
    let text = with_soleus(|m| m.replace("<max_isometric_force>6194.84262295082</max_isometric_force>", ""));
    assert_eq!(osim::read(&text).unwrap().muscle("soleus_r").unwrap().millard().unwrap().params.max_isometric_force, 546.0);
    let text = text.replace("<max_isometric_force>546</max_isometric_force>", "");
    let error = osim::scenario(&text, "soleus_r", None).unwrap_err().to_string();
    assert!(error.starts_with("soleus_r/max_isometric_force: is missing"), "{error}");

    // another type: listed, not supported, refused by name and type
    let text = model_text(GAIT2392).replacen("<Millard2012EquilibriumMuscle name=\"soleus_r\">", "<Thelen2003Muscle name=\"soleus_r\">", 1);
    let text = {
        let start = text.find("<Thelen2003Muscle name=\"soleus_r\">").unwrap();
        let end = start + text[start..].find("</Millard2012EquilibriumMuscle>").unwrap();
        format!("{}</Thelen2003Muscle>{}", &text[..end], &text[end + "</Millard2012EquilibriumMuscle>".len()..])
    };
    let listing = osim::read(&text).unwrap();
    let thelen = listing.muscle("soleus_r").unwrap();
    assert_eq!((thelen.kind.as_str(), thelen.supported), ("Thelen2003Muscle", false));
    assert_eq!(listing.muscles.iter().filter(|m| m.supported).count(), 91);
    let error = osim::scenario(&text, "soleus_r", None).unwrap_err().to_string();
    assert!(error.contains("soleus_r: is a Thelen2003Muscle, which hillsim does not run"), "{error}");

    // a muscle that is not there, a preset that is not there
    let error = osim::scenario(&model_text(GAIT2392), "soleus", None).unwrap_err().to_string();
    assert!(error.starts_with("\"soleus\": no muscle of that name in the file (its first: glut_med1_r"), "{error}");
    assert!(osim::scenario(&model_text(GAIT2392), "soleus_r", Some("nope")).unwrap_err().to_string().contains("preset"));

    // the file itself
    let file_errors = [
        ("malformed XML", "<OpenSimDocument Version=\"40000\"><Model name=\"m\"><ForceSet>".to_string(), "file: is not well-formed XML"),
        ("mismatched tags", "<OpenSimDocument><Model></ForceSet></OpenSimDocument>".to_string(), "file: is not well-formed XML"),
        ("not a model", "<html><body/></html>".to_string(), "file: is not an OpenSim model: its root is <html>"),
        ("a DTD (entity expansion)", "<!DOCTYPE m [<!ENTITY a \"aaaa\">]><OpenSimDocument><Model/></OpenSimDocument>".to_string(), "file: is not well-formed XML"),
        ("empty", String::new(), "file: is not well-formed XML"),
        ("far too large", format!("<OpenSimDocument><Model>{}</Model></OpenSimDocument>", " ".repeat(osim::MAX_FILE_BYTES)), "file: is 33554482 bytes: at most 33554432 bytes are read"),
    ];
    for (what, text, expected) in file_errors {
        let error = osim::read(&text).unwrap_err().to_string();
        assert!(error.contains(expected), "{what}: {error:?} does not contain {expected:?}");
    }
    // a model with no muscles, deeply nested elements: read, nothing panics
    assert!(osim::read("<OpenSimDocument><Model name=\"empty\"/></OpenSimDocument>").unwrap().muscles.is_empty());
    let deep = format!("<OpenSimDocument><Model>{}{}</Model></OpenSimDocument>", "<a>".repeat(100_000), "</a>".repeat(100_000));
    let _ = osim::read(&deep);
}

// ---- the XML reader against a well-kept XML crate -----------------------------------------

/// hillsim's XML reader and roxmltree read a file into the same tree: the same elements, in the
/// same order, with the same attributes and the same text.
fn same_tree(text: &str, what: &str) -> usize {
    let ours = osim::xml::Document::parse(text, 10_000_000).unwrap_or_else(|e| panic!("{what}: {e}"));
    let theirs = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("{what}: roxmltree: {e}"));
    let mut stack = vec![(ours.root(), theirs.root_element())];
    let mut count = 0;
    while let Some((a, b)) = stack.pop() {
        count += 1;
        assert_eq!(a.name(), b.tag_name().name(), "{what}");
        let attributes: Vec<(&str, &str)> = b.attributes().map(|x| (x.name(), x.value())).collect();
        for (name, value) in &attributes {
            assert_eq!(a.attribute(name), Some(*value), "{what}: <{}> {name}", a.name());
        }
        let text: String = b.children().filter(|n| n.is_text()).filter_map(|n| n.text()).collect();
        assert_eq!(a.text(), text, "{what}: text of <{}>", a.name());
        let (ca, cb): (Vec<_>, Vec<_>) = (a.children().collect(), b.children().filter(|n| n.is_element()).collect());
        assert_eq!(ca.len(), cb.len(), "{what}: children of <{}>", a.name());
        stack.extend(ca.into_iter().zip(cb));
    }
    count
}

#[test]
fn the_xml_reader_reads_model_files_as_roxmltree_does() {
    for file in [RAJAGOPAL, GAIT2392] {
        let elements = same_tree(&model_text(file), file);
        eprintln!("{file}: {elements} elements read alike");
    }
    let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/osim");
    for entry in std::fs::read_dir(&corpus).unwrap() {
        let path = entry.unwrap().path();
        // (the corpus holds bytes that are not UTF-8 too: the page and CLI refuse those before the reader)
        let Ok(text) = String::from_utf8(std::fs::read(&path).unwrap()) else { continue };
        let name = path.display().to_string();
        match (osim::xml::Document::parse(&text, 10_000_000), roxmltree::Document::parse(&text)) {
            (Ok(_), Ok(_)) => {
                same_tree(&text, &name);
            }
            (Err(_), Err(_)) => {}
            // (hillsim's reader does not check what a declaration or processing instruction says,
            // nor every character class of names and text: fuzzed input finds such differences)
            (Ok(_), Err(theirs)) => eprintln!("{name}: read, where roxmltree refuses it ({theirs})"),
            (Err(ours), Ok(_)) => panic!("{name}: refused ({ours}), where roxmltree reads it"),
        }
    }
}

/// The fuzz corpus of the reader (fuzz/corpus/osim) replays cleanly: each file is listed or
/// refused, each muscle gives a scenario or a message, and each scenario runs or says why not.
#[test]
fn the_osim_fuzz_corpus_replays_cleanly() {
    let corpus = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/osim");
    let mut count = 0;
    for entry in std::fs::read_dir(&corpus).unwrap() {
        let path = entry.unwrap().path();
        let Ok(text) = String::from_utf8(std::fs::read(&path).unwrap()) else { continue };
        count += 1;
        let Ok(file) = osim::read(&text) else { continue };
        for muscle in file.muscles.iter().take(3) {
            // (names may repeat in a fuzzed file: the scenario is the first muscle's of the name)
            let muscle = file.muscle(&muscle.name).unwrap();
            match osim::scenario(&text, &muscle.name, None) {
                Ok(mut scenario) => {
                    assert!(muscle.supported);
                    scenario.t_end = scenario.t_end.min(0.05);
                    if let Ok(run) = hillsim::simulate(&scenario) {
                        assert!(run.data.iter().all(|x| x.is_finite()), "{}", path.display());
                    }
                }
                Err(e) if !muscle.supported => assert_eq!(muscle.error.as_deref(), Some(e.to_string().as_str())),
                Err(e) => assert!(!e.to_string().is_empty()),
            }
        }
    }
    assert!(count >= 8, "{count} corpus files");
}

// ---- the reader's parts: numbers as C reads them, the XML reader ------------------------------

#[test]
    fn numbers_read_as_c_reads_them() {
        for (text, value) in [
            ("0.1", 0.1),
            ("+0.5", 0.5),
            (".5", 0.5),
            ("-.5", -0.5),
            ("5.", 5.0),
            ("1e-05", 1e-5),
            ("1E3", 1e3),
                ("-0", -0.0),
            ("4.9000000000000002e-02", 0.049),
            ("6194.84262295082", 6194.84262295082),
            ("0.14999999999999999", 0.15),
            ("2.2250738585072014e-308", f64::MIN_POSITIVE),
            ("0.035450291324676", 0.035450291324676),
            ("1.005", 1.005),
            ("-0.0001", -0.0001),
            ("1e-007", 1e-7),
        ] {
            let x = osim::read_number(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(x.to_bits(), value.to_bits(), "{text}");
            assert_eq!(x.to_bits(), text.parse::<f64>().unwrap().to_bits(), "{text}: as Rust reads it");
        }
        for text in ["abc", "0,2", "1 2", "+", ".", "-", "1e", "1e+", "0x10", "1.2.3", "--1", "+-1", "1e5.5", "", "007", "true", "null", "[1]", "\"1\""] {
            assert!(osim::read_number(text).unwrap_err().ends_with("is not a number"), "{text}");
        }
        // (beyond f64's range is no number either: serde_json refuses it)
        for text in ["1e400", "-1e999"] {
            assert!(osim::read_number(text).unwrap_err().ends_with("is not a number"), "{text}");
        }
        for text in ["Inf", "-inf", "NaN", "infinity"] {
            assert!(osim::read_number(text).unwrap_err().ends_with("is not a finite number"), "{text}");
        }
    }

fn parse(text: &str) -> Result<osim::xml::Document<'_>, String> {
    osim::xml::Document::parse(text, 1000)
}

#[test]
fn reads_what_model_files_hold() {
    let text = "\u{feff}<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<!-- a -->\n<A Version='30000'>\n <B name=\"x &amp; y\">1 &lt; 2<!-- c --> &#65;&#x42;<![CDATA[<raw>]]></B>\n <C/><C  k = \"v\" />\n</A>\n<!-- after -->\n";
    let d = parse(text).unwrap();
    let a = d.root();
    assert_eq!((a.name(), a.attribute("Version")), ("A", Some("30000")));
    let b = a.child("B").unwrap();
    assert_eq!(b.attribute("name"), Some("x & y"));
    assert_eq!(b.text(), "1 < 2 AB<raw>");
    assert_eq!(b.parent().unwrap().name(), "A");
    assert_eq!(a.children().map(|c| c.name()).collect::<Vec<_>>(), ["B", "C", "C"]);
    assert_eq!(d.elements().map(|c| c.name()).collect::<Vec<_>>(), ["A", "B", "C", "C"]);
    assert_eq!(a.children().nth(2).unwrap().attribute("k"), Some("v"));
    assert_eq!(a.text().trim(), "");
}

#[test]
fn refuses_what_is_not_well_formed() {
    for (text, expected) in [
        ("", "no root element"),
        ("   ", "no root element"),
        ("<a>", "an element is not closed at line 1, column 4"),
        ("<a></b>", "a closing tag does not match"),
        ("<a/></a>", "a closing tag closes nothing"),
        ("<a/><b/>", "a second root element"),
        ("x<a/>", "text outside the root element at line 1, column 1"),
        ("<a/>\nx", "text outside the root element at line 2, column 1"),
        ("<a b=c/>", "must be quoted"),
        ("<a b='1' b='2'/>", "given twice"),
        ("<a b='<'/>", "a '<' in an attribute's value"),
        ("<a b='1'c='2'/>", "a space was expected"),
        ("<a>&nbsp;</a>", "an unknown reference"),
        ("<a>& b</a>", "an '&' that starts no reference"),
        ("<a>&#0;</a>", "an unknown reference"),
        ("<a>&#xD800;</a>", "an unknown reference"),
        ("<!DOCTYPE a [<!ENTITY e 'x'>]><a>&e;</a>", "a DTD (<!DOCTYPE ...>) is not read"),
        ("<a><!-- x </a>", "a comment is not closed"),
        ("<a><![CDATA[ x </a>", "a CDATA section is not closed"),
        ("<1a/>", "a name was expected"),
        ("<a", "a tag is not closed"),
        ("<a b", "'=' was expected"),
        ("<a b='x", "is not closed"),
        ("<?xml version='1.0'", "a processing instruction is not closed"),
    ] {
        let error = parse(text).unwrap_err();
        assert!(error.contains(expected), "{text:?}: {error:?} does not contain {expected:?}");
    }
    assert!(osim::xml::Document::parse("<a><b/><b/><b/></a>", 3).unwrap_err().contains("too many elements"));
}

#[test]
fn deep_nesting_is_no_recursion() {
    let deep = format!("{}{}", "<a>".repeat(200_000), "</a>".repeat(200_000));
    let d = osim::xml::Document::parse(&deep, 1_000_000).unwrap();
    assert_eq!(d.root().name(), "a");
}

/// The page's built-in real muscles (`www/real-muscles.js`, written by `tools/real-muscles.mjs`)
/// are gait2392's own: each reads to the same model and the same scenario as from the whole file.
#[test]
fn the_pages_built_in_muscles_are_the_model_files_own() {
    let module = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("www/real-muscles.js")).unwrap();
    let literal = module.lines().find_map(|l| l.strip_prefix("export const REAL_MUSCLES_OSIM = ")).expect("REAL_MUSCLES_OSIM");
    let built_in: String = serde_json::from_str(literal.trim_end_matches(';')).unwrap();
    let whole = model_text(GAIT2392);
    let (ours, theirs) = (osim::read(&built_in).unwrap(), osim::read(&whole).unwrap());
    assert_eq!(ours.model_name, theirs.model_name);
    assert_eq!(ours.muscles.len(), 6);
    for muscle in &ours.muscles {
        assert!(muscle.supported, "{}", muscle.name);
        assert_eq!(muscle, theirs.muscle(&muscle.name).unwrap(), "{}: listing", muscle.name);
        assert_eq!(muscle.millard().unwrap(), theirs.muscle(&muscle.name).unwrap().millard().unwrap(), "{}: model", muscle.name);
        let scenario = |text: &str| osim::scenario(text, &muscle.name, Some("millard-suspended")).unwrap().to_value();
        assert_eq!(scenario(&built_in), scenario(&whole), "{}: scenario", muscle.name);
    }
}

/// Two JSON values alike as JS reads them: numbers by their f64 (serde_json's 3549.0 and the
/// listing's 3549 are one number there).
fn alike(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64().map(f64::to_bits) == y.as_f64().map(f64::to_bits),
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| alike(x, y)),
        (Value::Object(x), Value::Object(y)) => x.len() == y.len() && x.iter().zip(y).all(|((kx, x), (ky, y))| kx == ky && alike(x, y)),
        _ => a == b,
    }
}

#[test]
fn the_listings_json_is_what_serde_writes_of_it() {
    let odd = "<OpenSimDocument Version=\"+30000\"><Model name=\"q&quot;\\&#9;ü&#1;\"><ForceSet><objects>\
        <Thelen2003Muscle name=\"a&quot;b\\c\"/><Millard2012EquilibriumMuscle name=\"m&#10;1\"><max_isometric_force>1</max_isometric_force></Millard2012EquilibriumMuscle>\
        </objects></ForceSet></Model></OpenSimDocument>";
    let texts = [model_text(RAJAGOPAL), model_text(GAIT2392), with_soleus(set("fiber_damping", "\"0,2\"")), odd.to_string()];
    for text in &texts {
        let listing = osim::read(text).unwrap();
        let ours: Value = serde_json::from_str(&listing.to_json()).unwrap_or_else(|e| panic!("{e}: {}", listing.to_json()));
        let theirs = serde_json::to_value(&listing).unwrap();
        assert!(alike(&ours, &theirs), "{ours}\n{theirs}");
    }
    // the document's version as u32's from_str reads it
    for version in ["40000", "+30000", "007", "", "+", "-1", "4.0", "4294967295", "4294967296", "1e4", "++1", " 30000 ", "３"] {
        let text = format!("<OpenSimDocument Version=\"{version}\"><Model/></OpenSimDocument>");
        assert_eq!(osim::read(&text).unwrap().version, version.trim().parse::<u32>().ok(), "{version:?}");
    }
}
