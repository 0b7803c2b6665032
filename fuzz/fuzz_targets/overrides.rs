//! A preset and `--set key=value` lines: the first byte picks the preset, the rest are lines.
#![no_main]

use hillsim::scenario::{Scenario, PRESET_NAMES};
use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    let preset = PRESET_NAMES[first as usize % PRESET_NAMES.len()];
    let base = Scenario::preset(preset).expect("preset");
    let sets: Vec<&str> = text.lines().take(16).collect();
    match base.with_overrides(&sets) {
        Ok(scenario) => common::run_checked(scenario),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
