//! Native timings of the summary-only path and of maps (no criterion: interleaved rounds,
//! median, so that a shared machine's noise hits every variant alike).
//!
//! `cargo bench --bench map` prints one JSON object per line: simulate vs summarize per run
//! (course Part 2, Millard suspended), a 40×40 course map per point, and the fixed cost of a
//! two-step run.

use hillsim::map::{map, Axis};
use hillsim::scenario::Scenario;
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// µs per call of each job, interleaved over `rounds` rounds.
fn time(jobs: &mut [(&str, Box<dyn FnMut()>)], repeats: usize, rounds: usize) -> Vec<f64> {
    let mut samples = vec![Vec::new(); jobs.len()];
    for _ in 0..rounds {
        for (i, (_, job)) in jobs.iter_mut().enumerate() {
            let t0 = Instant::now();
            for _ in 0..repeats {
                job();
            }
            samples[i].push(t0.elapsed().as_secs_f64() * 1e6 / repeats as f64);
        }
    }
    samples.into_iter().map(median).collect()
}

fn log_axis(key: &str, from: f64, to: f64, n: usize) -> Axis {
    Axis { key: key.into(), values: (0..n).map(|i| from * (to / from).powf(i as f64 / (n - 1) as f64)).collect() }
}

fn main() {
    let part2 = Scenario::preset("assignment-part2").unwrap();
    // (for a profiler: N runs of one kind, HILLSIM_PROFILE_KIND = summarize | simulate | map,
    // the last as N points of a one-axis K_SE map)
    if let Ok(n) = std::env::var("HILLSIM_PROFILE_RUNS") {
        let n = n.parse::<usize>().unwrap_or(1000);
        match std::env::var("HILLSIM_PROFILE_KIND").as_deref() {
            Ok("simulate") => (0..n).for_each(|_| drop(black_box(hillsim::simulate(&part2).unwrap()))),
            Ok("map") => drop(black_box(map(&part2, &log_axis("k_se", 400.0, 600.0, n), None).unwrap())),
            _ => (0..n).for_each(|_| drop(black_box(hillsim::summarize(&part2).unwrap()))),
        }
        return;
    }
    let suspended = Scenario::preset("millard-suspended").unwrap();
    let two_step = part2.with_number("t_end", 0.002).unwrap();
    let millard_short = Scenario::preset("millard-isometric").unwrap().with_number("t_end", 0.0001).unwrap();
    let (a, b, c, d, e, f) = (part2.clone(), part2.clone(), suspended.clone(), suspended.clone(), two_step.clone(), two_step.clone());
    let (g, h) = (millard_short.clone(), millard_short.clone());
    let mut jobs: Vec<(&str, Box<dyn FnMut()>)> = vec![
        ("part2 simulate", Box::new(move || drop(black_box(hillsim::simulate(&a).unwrap())))),
        ("part2 summarize", Box::new(move || drop(black_box(hillsim::summarize(&b).unwrap())))),
        ("millard-suspended simulate", Box::new(move || drop(black_box(hillsim::simulate(&c).unwrap())))),
        ("millard-suspended summarize", Box::new(move || drop(black_box(hillsim::summarize(&d).unwrap())))),
        ("part2 two-step simulate", Box::new(move || drop(black_box(hillsim::simulate(&e).unwrap())))),
        ("part2 two-step summarize", Box::new(move || drop(black_box(hillsim::summarize(&f).unwrap())))),
        ("millard isometric 0.1 ms simulate", Box::new(move || drop(black_box(hillsim::simulate(&g).unwrap())))),
        ("millard isometric 0.1 ms summarize", Box::new(move || drop(black_box(hillsim::summarize(&h).unwrap())))),
    ];
    let us = time(&mut jobs, 20, 15);
    for ((label, _), us) in jobs.iter().zip(us) {
        println!("{{\"label\": \"{label}\", \"us_per_run\": {us:.3}}}");
    }
    // a 40×40 course map (K_SE × mass, log), per point
    let (x, y) = (log_axis("k_se", 100.0, 10000.0, 40), log_axis("mass", 0.5, 10.0, 40));
    let mut per_point = Vec::new();
    for _ in 0..7 {
        let t0 = Instant::now();
        black_box(map(&part2, &x, Some(&y)).unwrap());
        per_point.push(t0.elapsed().as_secs_f64() * 1e6 / 1600.0);
    }
    println!("{{\"label\": \"course map 40x40\", \"us_per_point\": {:.3}}}", median(per_point));
}
