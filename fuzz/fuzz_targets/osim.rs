//! Arbitrary bytes as an OpenSim model file: the reader must reject or list it without
//! panicking; each muscle it lists must give a scenario or a proper error, and a scenario must
//! run (with a step cap) to finite numbers or a proper error.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match hillsim::osim::read(text) {
        Ok(file) => {
            let _ = serde_json::to_string(&file).expect("the listing serializes");
            for muscle in file.muscles.iter().take(3) {
                match hillsim::osim::scenario(text, &muscle.name, None) {
                    Ok(mut scenario) => {
                        assert!(file.muscle(&muscle.name).expect("listed").supported, "{}: a scenario for a muscle listed as not supported", muscle.name);
                        scenario.t_end = scenario.t_end.min(0.05);
                        common::run_checked(scenario);
                    }
                    Err(e) => {
                        let message = e.to_string();
                        assert!(!message.is_empty());
                        // a muscle listed as not supported is refused with the listing's reason
                        // (the first muscle of that name: names may repeat in a fuzzed file)
                        let first = file.muscle(&muscle.name).expect("listed");
                        if !first.supported {
                            assert_eq!(first.error.as_deref(), Some(message.as_str()));
                        }
                    }
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
