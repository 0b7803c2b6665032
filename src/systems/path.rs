//! A prescribed musculotendon length: l_MT(t) [m], a sinusoid
//! l_MT = mean + amplitude·sin(2π·frequency·t + phase), or points (t [s], l [m]) joined by
//! straight lines and constant after the last. Work loops and length-controlled experiments.
//!
//! State: [W_path], the work the musculotendon has delivered to the apparatus [J],
//! dW/dt = F_T·v_MT,shortening. The fiber starts in static equilibrium at l_MT(0) (the path
//! taken at rest), which the summary's initialization reports.

use super::{Drive, Start, System};
use crate::error::{Error, Result};
use crate::muscles::{Muscle, MuscleSample, Path};
use crate::output::ColumnInfo;
use crate::schema::{format_number, ObjectReader, Range};
use serde::Serialize;

/// How the path length is prescribed.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum LengthProgram {
    /// mean + amplitude·sin(2π·frequency·t + phase) [m, m, Hz, rad].
    Sine { mean: f64, amplitude: f64, frequency: f64, phase: f64 },
    /// (t [s], l [m]) pairs, times increasing: linear between them, constant after the last.
    Points { points: Vec<[f64; 2]> },
}

/// Most points a path may list.
pub const MAX_PATH_POINTS: usize = 100_000;

impl LengthProgram {
    /// Read the `length` object of a path system.
    pub fn read(reader: &mut ObjectReader) -> Result<LengthProgram> {
        let program = match reader.tag("type", &["sine", "points"])? {
            "sine" => {
                let mean = reader.number("mean", 0.3, "m", Range::above(0.0, 100.0))?;
                let amplitude = reader.number("amplitude", 0.01, "m", Range::closed(0.0, 100.0))?;
                if amplitude >= mean {
                    return Err(reader.error("amplitude", amplitude, "m", format!("must be less than mean = {} m (the path would reach zero length)", format_number(mean))));
                }
                LengthProgram::Sine {
                    mean,
                    amplitude,
                    frequency: reader.number("frequency", 2.0, "Hz", Range::closed(0.0, 1e4))?,
                    phase: reader.number("phase", 0.0, "rad", Range::closed(-1e3, 1e3))?,
                }
            }
            _ => {
                let points = reader.points("points", MAX_PATH_POINTS)?;
                for (i, w) in points.windows(2).enumerate() {
                    if !(w[1][0] > w[0][0]) {
                        return Err(Error::InvalidField {
                            field: format!("{}.{}", reader.path_of("points"), i + 1),
                            value: format!("[{}, {}]", format_number(w[1][0]), format_number(w[1][1])),
                            unit: "s, m",
                            allowed: format!("must come after the point before it (t = {} s): times must increase", format_number(w[0][0])),
                        });
                    }
                }
                if let Some(bad) = points.iter().position(|p| !(p[0] >= 0.0 && p[1] > 0.0 && p[1] <= 100.0)) {
                    return Err(Error::InvalidField {
                        field: format!("{}.{bad}", reader.path_of("points")),
                        value: format!("[{}, {}]", format_number(points[bad][0]), format_number(points[bad][1])),
                        unit: "s, m",
                        allowed: "must have a time ≥ 0 s and a length in (0, 100] m".into(),
                    });
                }
                LengthProgram::Points { points }
            }
        };
        reader.finish()?;
        Ok(program)
    }

    /// l_MT [m] and dl_MT/dt [m/s] at time t.
    #[inline]
    pub fn at(&self, t: f64) -> Path {
        match self {
            LengthProgram::Sine { mean, amplitude, frequency, phase } => {
                let omega = 2.0 * std::f64::consts::PI * frequency;
                let (sin, cos) = (omega * t + phase).sin_cos();
                Path { length: mean + amplitude * sin, lengthening_speed: amplitude * omega * cos }
            }
            LengthProgram::Points { points } => {
                // the segment that holds t (from the right at a corner: its breakpoint)
                let i = points.partition_point(|p| p[0] <= t);
                match (i, points.len()) {
                    (0, _) => Path { length: points[0][1], lengthening_speed: 0.0 },
                    (i, n) if i == n => Path { length: points[n - 1][1], lengthening_speed: 0.0 },
                    (i, _) => {
                        let ([t0, l0], [t1, l1]) = (points[i - 1], points[i]);
                        let slope = (l1 - l0) / (t1 - t0);
                        Path { length: l0 + slope * (t - t0), lengthening_speed: slope }
                    }
                }
            }
        }
    }
}

/// The prescribed path ready to run.
#[derive(Clone, Debug)]
pub struct PrescribedPath {
    pub length: LengthProgram,
}

impl PrescribedPath {
    pub const COLUMNS: &'static [ColumnInfo] = &[
        ColumnInfo { name: "musculotendon_velocity", unit: "m/s", description: "musculotendon shortening velocity, positive when shortening" },
        ColumnInfo { name: "path_power", unit: "W", description: "power the musculotendon delivers to the apparatus, tendon force × shortening velocity" },
        ColumnInfo { name: "path_work", unit: "J", description: "work the musculotendon has delivered to the apparatus (positive: the muscle did work on it)" },
    ];
}

impl System for PrescribedPath {
    fn state_count(&self) -> usize {
        1
    }

    #[inline]
    fn drive(&self, t: f64, _y: &[f64]) -> Drive {
        Drive::Path(self.length.at(t))
    }

    #[inline]
    fn derivatives(&self, _y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        dy[0] = -sample.tendon_force * sample.path.lengthening_speed;
    }

    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        let length = self.length.at(0.0).length;
        let initialization = muscle.start_at(length, y_muscle)?;
        y[0] = 0.0;
        Ok(Start { path_length: length, initialization, notes: Vec::new() })
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        Self::COLUMNS
    }

    #[inline]
    fn record(&self, _t: f64, y: &[f64], sample: &MuscleSample, out: &mut [f64]) {
        super::record_work_delivered(sample, y[0], out);
    }

    fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        match &self.length {
            LengthProgram::Points { points } => points.iter().map(|p| p[0]).filter(|&t| t > 0.0 && t < t_end).collect(),
            LengthProgram::Sine { .. } => Vec::new(),
        }
    }

    fn energy_columns(&self) -> Option<&'static [&'static str]> {
        Some(&["path_work"])
    }
}
