//! A run as an OpenSim Storage file (.sto, version 1), which OpenSim's `TimeSeriesTable` and
//! `Storage` read.
//!
//! ```text
//! soleus_r (Rajagopal2015)        the run's name
//! version=1
//! nRows=1001                      data rows
//! nColumns=27                     columns, time included
//! inDegrees=no                    angles are in radians
//! units.time=s                    one line per column: its unit
//! units.tendon_force=N
//! …
//! endheader
//! time activation tendon_force …      the labels (tab-separated)
//! 0 0.01 3.2e-5 …                      the rows (tab-separated)
//! ```
//!
//! Columns that OpenSim's `Muscle` has an output for carry that output's name and OpenSim's
//! sign: `muscle_length` is `fiber_length`, `muscle_force` is `fiber_force`, `muscle_velocity`
//! (shortening positive) is `fiber_velocity` (lengthening positive, so negated), and so on (see
//! [`OPENSIM_NAMES`]). The rest keep hillsim's names (`norm_muscle_velocity` among them: it is
//! v/l_opt, where OpenSim's `normalized_fiber_velocity` is v/(l_opt·v_max)). Numbers are written in the shortest form
//! that reads back to the same f64.

use crate::output::Run;

/// hillsim's column and OpenSim's output of the same quantity, one pair a line, with a `-` before
/// OpenSim's name where its sign is the opposite (velocities: OpenSim's are positive when
/// lengthening). Text, so that the page (`stoNames()`) gets it as it is.
pub const OPENSIM_NAMES: &str = "\
time time
excitation excitation
activation activation
muscle_force fiber_force
tendon_force tendon_force
muscle_length fiber_length
tendon_length tendon_length
muscle_velocity -fiber_velocity
tendon_power tendon_power
norm_muscle_length normalized_fiber_length
active_force_length_multiplier active_force_length_multiplier
force_velocity_multiplier force_velocity_multiplier
passive_force_multiplier passive_force_multiplier";

/// A column's name in the .sto file and the factor its values are written with.
pub fn sto_column(name: &str) -> (&str, f64) {
    let theirs = OPENSIM_NAMES.lines().find_map(|line| line.split_once(' ').filter(|(ours, _)| *ours == name).map(|(_, theirs)| theirs));
    match theirs {
        Some(theirs) => theirs.strip_prefix('-').map_or((theirs, 1.0), |flipped| (flipped, -1.0)),
        None => (name, 1.0),
    }
}

impl Run {
    /// The run as an OpenSim Storage file (version 1) named `name` (its first line; a name
    /// with an `=` in it, or none, becomes "hillsim").
    pub fn to_sto(&self, name: &str) -> String {
        use std::fmt::Write;
        let first_line: String = name.chars().filter(|c| !c.is_control()).collect();
        let first_line = if first_line.trim().is_empty() || first_line.contains('=') || first_line.trim() == "endheader" { "hillsim".to_string() } else { first_line };
        let mut out = String::with_capacity(self.rows * self.columns.len() * 20 + 2000);
        let _ = writeln!(out, "{first_line}");
        let _ = writeln!(out, "version=1");
        let _ = writeln!(out, "nRows={}", self.rows);
        let _ = writeln!(out, "nColumns={}", self.columns.len());
        let _ = writeln!(out, "inDegrees=no");
        let columns: Vec<(&str, f64)> = self.columns.iter().map(|c| sto_column(c.name)).collect();
        for (column, (name, _)) in self.columns.iter().zip(&columns) {
            let _ = writeln!(out, "units.{name}={}", column.unit);
        }
        let _ = writeln!(out, "endheader");
        out.push_str(&columns.iter().map(|(name, _)| *name).collect::<Vec<_>>().join("\t"));
        out.push('\n');
        for row in 0..self.rows {
            for (i, (_, factor)) in columns.iter().enumerate() {
                if i > 0 {
                    out.push('\t');
                }
                let _ = write!(out, "{:?}", factor * self.data[i * self.rows + row]);
            }
            out.push('\n');
        }
        out
    }
}
