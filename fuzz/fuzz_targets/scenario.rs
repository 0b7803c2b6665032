//! Arbitrary bytes as scenario JSON: the reader must reject or accept without panicking, and
//! an accepted scenario must run (with a step cap) to finite numbers or a proper error.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match hillsim::scenario::Scenario::from_json(text) {
        Ok(scenario) => common::run_checked(scenario),
        Err(e) => {
            let message = e.to_string();
            assert!(!message.is_empty());
        }
    }
});
