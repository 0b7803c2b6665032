//! Isometric: both ends of the musculotendon fixed, l_MT constant [m]. No states.

use super::{Drive, Start, System};
use crate::error::Result;
use crate::muscles::{Muscle, MuscleSample, Path};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Isometric {
    /// The fixed musculotendon length [m].
    pub length: f64,
}

impl Isometric {
    pub const COLUMNS: &'static [crate::output::ColumnInfo] = &[];
}

impl System for Isometric {
    fn state_count(&self) -> usize {
        0
    }

    #[inline(always)]
    fn drive(&self, _t: f64, _y: &[f64]) -> Drive {
        Drive::Path(Path { length: self.length, lengthening_speed: 0.0 })
    }

    #[inline(always)]
    fn derivatives(&self, _y: &[f64], _sample: &MuscleSample, _dy: &mut [f64]) {}

    fn start<M: Muscle>(&mut self, muscle: &M, y_muscle: &mut [f64], _y: &mut [f64]) -> Result<Start> {
        let initialization = muscle.start_at(self.length, y_muscle)?;
        Ok(Start { path_length: self.length, initialization, notes: Vec::new() })
    }
}
