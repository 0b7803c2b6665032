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
    /// Print the complete scenario JSON of a preset or file, after overrides.
    Scenario {
        scenario: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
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
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Csv,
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
            })
        }
        Command::Scenario { scenario, set } => Ok(load(&scenario, &set)?.to_json() + "\n"),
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
