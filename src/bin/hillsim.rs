//! `hillsim`: run scenarios, print scenario JSON and sample curves from the command line.

use clap::{Parser, Subcommand, ValueEnum};
use hillsim::curves::millard::{CurveMode, MillardCurves, CURVE_NAMES};
use hillsim::scenario::{Scenario, PRESET_NAMES, SET_ALIASES};
use hillsim::schema::format_number;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "hillsim", version, about = "Hill-type muscle simulator: the course Hill model and Millard 2013")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a preset or a scenario JSON file and write the columns to stdout.
    Run {
        /// A preset name (see `hillsim presets`) or a path to a scenario JSON file ("-" = stdin).
        scenario: String,
        /// Override a field: key=value, with a short key (tau, k_se, mass, dt, t_end, ...) or a dotted path (model.k_se).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
    },
    /// Print the complete scenario JSON of a preset or file, after overrides. With --osim and
    /// --muscle: that muscle of an OpenSim model file in the preset's scenario (without a
    /// preset, isometric at l_opt·cos φ + l_ts).
    Scenario {
        /// A preset or a scenario JSON file; with --osim, an optional preset.
        scenario: Option<String>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// An OpenSim model file (.osim, 4.x or 3.x).
        #[arg(long, value_name = "FILE", requires = "muscle")]
        osim: Option<String>,
        /// The muscle of the --osim file (a Millard2012EquilibriumMuscle).
        #[arg(long, value_name = "NAME", requires = "osim")]
        muscle: Option<String>,
    },
    /// List the muscles of an OpenSim model file (.osim): name, type, F0, l_opt, l_ts, pennation,
    /// damping, tendon, and whether hillsim runs it (or why not).
    Osim {
        file: String,
        /// Output format: a table, or JSON with every property of each muscle.
        #[arg(long, value_enum, default_value_t = Listing::Table)]
        format: Listing,
    },
    /// Print a Millard curve as CSV x,value,derivative at each X (OpenSim's argument and sign).
    Curve {
        /// active_force_length, fiber_force_length, force_velocity, force_velocity_inverse or tendon_force_length.
        name: String,
        /// Which in-muscle parameter set: damped (also rigid tendon) or undamped (elastic, no damping).
        #[arg(long, value_enum, default_value_t = Mode::Damped)]
        mode: Mode,
        /// Curve arguments: l/l_opt, l_T/l_ts, v/(l_opt·v_max) lengthening positive, or the FV multiplier.
        #[arg(allow_negative_numbers = true, required = true)]
        x: Vec<f64>,
    },
    /// List the presets and the short --set keys.
    Presets,
    /// Run a classic experiment (a family of runs) on a base scenario's muscle and print the
    /// derived table (CSV) or the table with every run's summary and the model curves (JSON).
    Experiment {
        /// force-velocity, force-length, quick-release, work-loop or stretch-shortening (see `hillsim experiments`).
        name: String,
        /// The base scenario whose muscle (and integrator) the experiment uses: a preset or a file.
        #[arg(long, default_value = "millard-isometric")]
        base: String,
        /// Override a field of the base scenario (as in `run`); it applies to every run of the family.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
    },
    /// List the experiments.
    Experiments,
    /// Run a scenario over a grid of two fields' values (x fastest) on every core and print
    /// each point's summary figures (CSV: one row per point; JSON: the figures as arrays).
    /// Threads: RAYON_NUM_THREADS (default: every core).
    Map {
        /// A preset name or a scenario JSON file ("-" = stdin).
        scenario: String,
        /// The x axis: KEY=FROM:TO:N[:log] (KEY as in --set, or tendon_stiffness [N/m]).
        #[arg(long, value_name = "KEY=FROM:TO:N[:log]")]
        x: String,
        /// The y axis (optional), as --x.
        #[arg(long, value_name = "KEY=FROM:TO:N[:log]")]
        y: Option<String>,
        /// A figure to print (repeatable; default: all). See the list in the error for a wrong name.
        #[arg(long = "figure", value_name = "NAME")]
        figure: Vec<String>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[arg(long, value_enum, default_value_t = MapFormat::Csv)]
        format: MapFormat,
    },
    /// Read scenarios as JSON Lines on stdin (one scenario object a line; blank lines are
    /// skipped) and print one summary JSON a line, in input order ({"line": N, "error": "..."}
    /// for a line that cannot run), on every core (RAYON_NUM_THREADS).
    Batch,
}

#[derive(Clone, Copy, ValueEnum)]
enum MapFormat {
    Csv,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
    Json,
    /// OpenSim Storage (version 1), OpenSim's output names where it has them
    Sto,
}

#[derive(Clone, Copy, ValueEnum)]
enum Listing {
    Table,
    Json,
}

#[derive(Clone, Copy, ValueEnum)]
enum Mode {
    Damped,
    Undamped,
}

fn load(source: &str, overrides: &[String]) -> Result<Scenario, String> {
    let base = if PRESET_NAMES.contains(&source) {
        Scenario::preset(source).map_err(|e| e.to_string())?
    } else {
        let text = if source == "-" {
            std::io::read_to_string(std::io::stdin()).map_err(|e| format!("cannot read stdin: {e}"))?
        } else {
            std::fs::read_to_string(source).map_err(|e| {
                format!("cannot read scenario file {source:?}: {e} (presets: {})", PRESET_NAMES.join(", "))
            })?
        };
        Scenario::from_json(&text).map_err(|e| e.to_string())?
    };
    if overrides.is_empty() {
        Ok(base)
    } else {
        base.with_overrides(overrides).map_err(|e| e.to_string())
    }
}

fn run(cli: Cli) -> Result<String, String> {
    match cli.command {
        Command::Run { scenario, set, format } => {
            let scenario = load(&scenario, &set)?;
            let run = hillsim::simulate(&scenario).map_err(|e| e.to_string())?;
            for warning in &run.summary.warnings {
                eprintln!("warning: {warning}");
            }
            Ok(match format {
                Format::Csv => run.to_csv(),
                Format::Json => {
                    let mut value = run.to_json_value();
                    value["scenario"] = scenario.to_value();
                    serde_json::to_string(&value).map_err(|e| e.to_string())? + "\n"
                }
                Format::Sto => run.to_sto(if scenario.name.is_empty() { "hillsim" } else { &scenario.name }),
            })
        }
        Command::Scenario { scenario, set, osim: Some(file), muscle: Some(muscle) } => {
            let preset = match scenario.as_deref() {
                Some(name) if !PRESET_NAMES.contains(&name) => return Err(format!("preset = \"{name}\" is not allowed: with --osim, give a preset ({}) or none", PRESET_NAMES.join(", "))),
                other => other,
            };
            let base = hillsim::osim::scenario(&read_osim(&file)?, &muscle, preset).map_err(|e| e.to_string())?;
            let scenario = if set.is_empty() { base } else { base.with_overrides(&set).map_err(|e| e.to_string())? };
            Ok(scenario.to_json() + "\n")
        }
        Command::Scenario { scenario: Some(scenario), set, .. } => Ok(load(&scenario, &set)?.to_json() + "\n"),
        Command::Scenario { scenario: None, .. } => Err(format!("scenario is missing: give a preset ({}), a scenario file, or --osim FILE --muscle NAME", PRESET_NAMES.join(", "))),
        Command::Osim { file, format } => {
            let listing = hillsim::osim::read(&read_osim(&file)?).map_err(|e| e.to_string())?;
            match format {
                Listing::Json => Ok(serde_json::to_string_pretty(&listing).map_err(|e| e.to_string())? + "\n"),
                Listing::Table => Ok(muscle_table(&listing)),
            }
        }
        Command::Curve { name, mode, x } => {
            let mode = match mode {
                Mode::Damped => CurveMode::Damped,
                Mode::Undamped => CurveMode::UndampedElastic,
            };
            let curves = MillardCurves::for_muscle(mode, 0.049, 1.4);
            let curve = curves.by_name(&name).ok_or_else(|| format!("curve = \"{name}\" is not allowed: must be one of {}", CURVE_NAMES.join(", ")))?;
            let mut out = String::from("x,value,derivative\n");
            for v in x {
                // (beyond its Bézier part a curve is a line: a huge x would print an infinite value)
                if !(v.abs() <= CURVE_ARGUMENT_LIMIT) {
                    return Err(format!("x = {} is not allowed: must be a finite number in [-1e6, 1e6]", format_number(v)));
                }
                let (value, derivative) = curve.value_and_derivative(v);
                out.push_str(&format!("{v:?},{value:?},{derivative:?}\n"));
            }
            Ok(out)
        }
        Command::Experiment { name, base, set, format } => {
            let outcome = hillsim::experiments::run(&name, &load(&base, &set)?).map_err(|e| e.to_string())?;
            #[allow(unreachable_patterns)]
            match format {
                Format::Csv => Ok(outcome.to_csv()),
                Format::Json => Ok(serde_json::to_string(&outcome.to_json_value()).map_err(|e| e.to_string())? + "\n"),
                _ => Err("an experiment is written as csv or json".into()),
            }
        }
        Command::Map { scenario, x, y, figure, set, format } => {
            let scenario = load(&scenario, &set)?;
            let x = parse_axis("--x", &x)?;
            let y = y.map(|y| parse_axis("--y", &y)).transpose()?;
            let map = parallel_map(&scenario, &x, y.as_ref()).map_err(|e| e.to_string())?;
            let all = map.figure_names();
            for name in &figure {
                if !all.contains(&name.as_str()) {
                    return Err(format!("--figure = \"{name}\" is not allowed: must be one of {}", all.join(", ")));
                }
            }
            let chosen: Vec<&str> = if figure.is_empty() { all } else { figure.iter().map(String::as_str).collect() };
            for (k, error) in map.error.iter().enumerate() {
                if let Some(error) = error {
                    eprintln!("warning: point {k} (x index {}, y index {}) did not run: {error}", k % map.nx, k / map.nx);
                }
            }
            match format {
                MapFormat::Csv => Ok(map.to_csv(&chosen)),
                MapFormat::Json => {
                    let mut value = serde_json::to_value(&map).map_err(|e| e.to_string())?;
                    value["figures"] = serde_json::Value::Object(chosen.iter().map(|&n| (n.to_string(), serde_json::json!(map.figures[n]))).collect());
                    Ok(serde_json::to_string(&value).map_err(|e| e.to_string())? + "\n")
                }
            }
        }
        Command::Batch => batch(),
        Command::Experiments => Ok(hillsim::experiments::EXPERIMENTS.iter().map(|e| format!("{:<20} {}\n", e.name, e.description)).collect()),
        Command::Presets => {
            let mut out = String::from("presets:\n");
            for name in PRESET_NAMES {
                out.push_str(&format!("  {name}\n"));
            }
            out.push_str("--set keys:\n");
            for (alias, path) in SET_ALIASES {
                out.push_str(&format!("  {alias:<20} {path}\n"));
            }
            Ok(out)
        }
    }
}

/// The text of an OpenSim model file, refused before reading when it is far too large.
fn read_osim(path: &str) -> Result<String, String> {
    let size = std::fs::metadata(path).map_err(|e| format!("cannot read model file {path:?}: {e}"))?.len();
    if size > hillsim::osim::MAX_FILE_BYTES as u64 {
        return Err(format!("file: is {size} bytes: at most {} bytes are read", hillsim::osim::MAX_FILE_BYTES));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read model file {path:?}: {e}"))?;
    String::from_utf8(bytes).map_err(|e| format!("file: is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
}

/// The muscles of a model file as a table.
fn muscle_table(file: &hillsim::osim::OsimFile) -> String {
    let version = file.version.map_or(String::new(), |v| format!(", version {v}"));
    let supported = file.muscles.iter().filter(|m| m.supported).count();
    let mut out = format!("model {:?}{version}: {} muscles, {supported} supported\n", file.model_name, file.muscles.len());
    out.push_str(&format!("{:<24} {:<30} {:>10} {:>8} {:>8} {:>9} {:>7} {:<7} {}\n", "name", "type", "F0 [N]", "l_opt [m]", "l_ts [m]", "pennation", "damping", "tendon", "supported"));
    for m in &file.muscles {
        let row = match m.millard() {
            Ok(model) if m.supported => {
                let p = &model.params;
                format!(
                    "{:>10} {:>9} {:>8} {:>9} {:>7} {:<7} yes",
                    format_number(hillsim::schema::round_to_digits(p.max_isometric_force, 6)),
                    format_number(p.optimal_fiber_length),
                    format_number(hillsim::schema::round_to_digits(p.tendon_slack_length, 6)),
                    format!("{:.4}", p.pennation_angle_at_optimal),
                    format_number(p.fiber_damping),
                    if p.rigid_tendon { "rigid" } else { "elastic" }
                )
            }
            _ => format!("{:>10} {:>9} {:>8} {:>9} {:>7} {:<7} no: {}", "-", "-", "-", "-", "-", "-", m.error.as_deref().unwrap_or("")),
        };
        out.push_str(&format!("{:<24} {:<30} {row}\n", m.name, m.kind));
    }
    out
}

/// `KEY=FROM:TO:N[:log]` as an axis; `option` names it in errors.
fn parse_axis(option: &str, text: &str) -> Result<hillsim::map::Axis, String> {
    let (key, range) = text.split_once('=').ok_or_else(|| format!("{option} = \"{text}\" is not allowed: must be KEY=FROM:TO:N[:log] (e.g. k_se=100:10000:40:log)"))?;
    let values = hillsim::map::parse_range(option, range).map_err(|e| e.to_string())?;
    Ok(hillsim::map::Axis { key: key.trim().to_string(), values })
}

/// The map with its points on every core (rayon): each point to its own slot, so the map is
/// the one `hillsim::map::map` gives on one thread.
fn parallel_map(scenario: &Scenario, x: &hillsim::map::Axis, y: Option<&hillsim::map::Axis>) -> hillsim::Result<hillsim::map::Map> {
    let grid = hillsim::map::Grid::new(scenario, x, y)?;
    let points = each((0..grid.nx * grid.ny).collect(), |&k| grid.run(k)).into_iter().collect::<hillsim::Result<Vec<_>>>()?;
    Ok(grid.collect(points))
}

/// `f` of each item, in order, on every core (rayon).
#[cfg(not(target_arch = "wasm32"))]
fn each<T: Sync, R: Send>(items: Vec<T>, f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// (the binary built for wasm32 by `wasm-pack test`, where rayon is not a dependency: in turn)
#[cfg(target_arch = "wasm32")]
fn each<T: Sync, R: Send>(items: Vec<T>, f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    items.iter().map(f).collect()
}

/// Lines read before their summaries are written (bounds memory on a long stream).
const BATCH_CHUNK: usize = 4096;

/// `hillsim batch`: JSON Lines in, one summary a line out, in order, in chunks on every core.
fn batch() -> Result<String, String> {
    use std::io::{BufRead, Write};
    let stdin = std::io::stdin().lock();
    let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
    let mut lines = stdin.lines().enumerate();
    loop {
        let chunk: Vec<(usize, String)> = lines.by_ref().take(BATCH_CHUNK).map(|(n, line)| line.map(|l| (n + 1, l))).collect::<Result<_, _>>().map_err(|e| format!("cannot read stdin: {e}"))?;
        if chunk.is_empty() {
            break;
        }
        let lines: Vec<(usize, String)> = chunk.into_iter().filter(|(_, line)| !line.trim().is_empty()).collect();
        let out = each(lines, |(n, line)| {
            let summary = Scenario::from_json(line).and_then(|s| hillsim::summarize(&s));
            match summary {
                Ok(summary) => serde_json::to_string(&summary).unwrap_or_default(),
                Err(e) => serde_json::json!({ "line": n, "error": e.to_string() }).to_string(),
            }
        });
        for line in out {
            writeln!(stdout, "{line}").map_err(|e| format!("cannot write stdout: {e}"))?;
        }
    }
    stdout.flush().map_err(|e| format!("cannot write stdout: {e}"))?;
    Ok(String::new())
}

/// Largest |X| `hillsim curve` takes (the curves' own domains are within [-10, 10]).
const CURVE_ARGUMENT_LIMIT: f64 = 1e6;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(text) => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            // a closed pipe (e.g. `| head`) is not an error worth a panic
            let _ = stdout.write_all(text.as_bytes());
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
