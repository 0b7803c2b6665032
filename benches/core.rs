//! Placeholder so the bench target builds; the benchmark owner replaces this file.
fn main() {}
