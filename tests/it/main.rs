//! One integration-test binary: the parts combined, the reference cases, the command.

// Test helpers outside #[test] functions unwrap known-good reference values.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod branch;
mod common;
mod components;
mod control;
mod damper;
mod dynamics;
mod friction;
mod metrics;
mod parts;
mod reference;
mod scenario;
mod spin_up;
