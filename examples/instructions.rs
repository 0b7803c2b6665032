//! A fixed amount of work for instruction counts under callgrind (`tools/instructions.sh`):
//! `instructions CASE RUNS` simulates (or, with CASE ending in `:summary`, summarizes) the
//! preset RUNS times. The count of RUNS = 10 minus RUNS = 0, over 10, is one run's.

use hillsim::Scenario;

fn main() {
    let mut args = std::env::args().skip(1);
    let case = args.next().expect("usage: instructions PRESET[:summary] RUNS");
    let runs: usize = args.next().and_then(|n| n.parse().ok()).expect("RUNS: a count");
    let (name, summary_only) = match case.strip_suffix(":summary") {
        Some(name) => (name, true),
        None => (case.as_str(), false),
    };
    let scenario = Scenario::preset(name).expect("a preset name");
    let mut checksum = 0.0;
    for _ in 0..runs {
        checksum += if summary_only {
            hillsim::summarize(&scenario).expect("runs").peak_tendon_force
        } else {
            hillsim::simulate(&scenario).expect("runs").summary.peak_tendon_force
        };
    }
    println!("{checksum}");
}
