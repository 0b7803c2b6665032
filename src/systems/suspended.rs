//! A mass hanging from the musculotendon under gravity, starting at rest in static
//! equilibrium (the lecture's 3-state system: x1 the path length, x2 its speed, x3 the
//! fiber length, the muscle's). The dynamics are the point mass's ([`Mass`]).

use super::mass::Mass;
use super::{Drive, Finished, Start, System};
use crate::error::{Error, Result};
use crate::muscles::{BeyondActiveRange, Muscle, MuscleSample};
use crate::muscles::millard::musculotendon::EquilibriumStatus;
use crate::output::{ColumnInfo, Initialization, Summary, Warning, WarningCode};
use crate::schema::{format_number, round_to_digits};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Suspended {
    pub load: Mass,
    /// Whether the muscle could not hold the weight at its start, so the mass was released
    /// with the tendon at slack (set by [`System::start`]).
    released: bool,
}

impl Suspended {
    pub const COLUMNS: &'static [ColumnInfo] = Mass::COLUMNS;

    /// A `mass` [kg] under `gravity` [m/s²]; `rest_length` [m] is where the path starts when the
    /// muscle holds no weight (optimal + tendon slack length).
    pub fn new(mass: f64, gravity: f64, rest_length: f64) -> Suspended {
        Suspended { load: Mass { mass, gravity, initial_length: rest_length }, released: false }
    }

    fn weight(&self) -> f64 {
        self.load.mass * self.load.gravity
    }

    fn describe_mass(&self) -> String {
        format!("{} kg mass", format_number(self.load.mass))
    }

    /// The message for a weight held past the active range: an error past twice its end.
    fn beyond_range(&self, beyond: &BeyondActiveRange) -> (bool, String) {
        let (mass, gravity) = (self.load.mass, self.load.gravity);
        let capacity_text = format!(
            "at the initial activation {} the muscle holds at most {} N within that range, a mass of {} kg",
            format_number(beyond.activation),
            format_number(round_to_digits(beyond.capacity, 4)),
            format_number(round_to_digits(if gravity > 0.0 { beyond.capacity / gravity } else { f64::INFINITY }, 4))
        );
        let (weight, stretch, end) = (format_number(round_to_digits(self.weight(), 4)), format_number(round_to_digits(beyond.norm_fiber_length, 4)), format_number(round_to_digits(beyond.curve_end, 4)));
        if beyond.norm_fiber_length > 2.0 * beyond.curve_end {
            (true, format!(
                "the muscle cannot hold the {} kg mass under g = {} m/s²: its weight {weight} N would stretch the fiber to {stretch} optimal lengths, more than twice the end of the active force-length curve ({end} optimal lengths); {capacity_text}. Use a lighter mass or a higher initial_activation",
                format_number(mass),
                format_number(gravity),
            ))
        } else {
            (false, format!(
                "the muscle cannot lift the {} kg mass: its weight {weight} N stretches the fiber to {stretch} optimal lengths, past the end of the active force-length curve ({end} optimal lengths), so only the passive fiber holds it; {capacity_text}",
                format_number(mass),
            ))
        }
    }
}

impl System for Suspended {
    fn state_count(&self) -> usize {
        2
    }

    #[inline]
    fn drive(&self, t: f64, y: &[f64]) -> Drive {
        self.load.drive(t, y)
    }

    #[inline]
    fn derivatives(&self, y: &[f64], sample: &MuscleSample, dy: &mut [f64]) {
        self.load.derivatives(y, sample, dy)
    }

    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], y: &mut [f64]) -> Result<Start> {
        // without weight nothing sets the hanging length: start as the horizontal mass does
        if self.weight() == 0.0 {
            return self.load.start(muscle, y_muscle, y);
        }
        let mut notes = Vec::new();
        let (path_length, initialization) = match muscle.start_holding(self.weight(), y_muscle)? {
            Some(held) => {
                if let Initialization::Equilibrium(eq) = held.initialization {
                    if eq.status == EquilibriumStatus::Failed {
                        return Err(Error::Numerical {
                            message: format!(
                                "no static equilibrium for a {} kg mass under g = {} m/s² at the initial activation: residual {:.3e} N; the muscle cannot hold it, use a lighter mass",
                                self.load.mass, self.load.gravity, eq.residual
                            ),
                        });
                    }
                }
                if let Some(beyond) = held.beyond_active_range {
                    let (fatal, message) = self.beyond_range(&beyond);
                    if fatal {
                        return Err(Error::Numerical { message });
                    }
                    notes.push(Warning { code: WarningCode::CannotLift, message });
                }
                (held.path_length, held.initialization)
            }
            None => {
                // the muscle holds nothing at its start: at rest with the tendon slack, released at t = 0
                muscle.start_at(self.load.initial_length, y_muscle)?;
                self.released = true;
                (self.load.initial_length, Initialization::ReleasedAtTendonSlack)
            }
        };
        self.load.initial_length = path_length;
        y[0] = path_length;
        y[1] = 0.0;
        Ok(Start { path_length, initialization, notes })
    }

    fn columns(&self) -> &'static [ColumnInfo] {
        self.load.columns()
    }

    #[inline]
    fn record(&self, t: f64, y: &[f64], sample: &MuscleSample, out: &mut [f64]) {
        self.load.record(t, y, sample, out)
    }

    fn peaks(&self) -> &'static [&'static str] {
        self.load.peaks()
    }

    /// The mass's figures, and whether the muscle lifted it.
    fn summarize(&self, run: &Finished, summary: &mut Summary) {
        self.load.summarize(run, summary);
        let (mass, gravity, weight) = (self.load.mass, self.load.gravity, self.weight());
        let (lo, f0) = (run.architecture.optimal_length, run.architecture.max_isometric_force);
        let last = summary.final_mass_position.unwrap_or(0.0);
        let falls = last < -1e-3 * lo;
        let note = if gravity > 0.0 && self.released && weight > f0 {
            // a muscle that holds nothing at its start peaks at F0max (α = 1, fL = 1)
            Some(format!(
                "the muscle cannot lift the {}: its weight {} N exceeds the maximum isometric force {} N, so the mass falls{}",
                self.describe_mass(),
                format_number(round_to_digits(weight, 4)),
                format_number(f0),
                if falls { format!(" ({} m by the end)", format_number(round_to_digits(-last, 3))) } else { String::new() }
            ))
        } else if gravity > 0.0 && falls && run.peak_tendon_force < weight {
            Some(format!("the muscle cannot lift the {mass} kg mass: peak tendon force {:.3} N is below its weight {weight:.3} N", run.peak_tendon_force))
        } else {
            None
        };
        if let Some(message) = note {
            summary.warn(WarningCode::CannotLift, message);
        }
    }
}
