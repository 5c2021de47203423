//! The damper test rig: a damper alone, driven by a prescribed displacement and voltage, as a
//! damper engineer characterises one; its force against a measured record; the damper's keys
//! identified from the record (`fit`).
//!
//! The damper's states are integrated by the classical Runge-Kutta method between the drive's
//! samples, each interval cut into as many sub-steps as the hysteresis's rate there needs
//! (`h λ <= 1.5`, `λ` the model's fastest rate at the interval's velocity), the drive linear
//! between samples. A record's velocity is the central difference of its displacement.

pub mod drive;
pub mod fit;
pub mod spec;
mod valve;

use serde::Serialize;
use touchdown_damper::{Hysteretic, rk4_step};

pub use drive::Drive;
pub use spec::{Damper, DamperSpec, DriveSpec, RigSpec};

/// The largest `h λ` of a sub-step (the classical Runge-Kutta method is stable to 2.78): on the
/// white-noise record the force is then within 0.35 N RMS of a pass at a fiftieth of it
/// (`tests/rig.rs`), against the 43 N a fitted model errs by.
pub const STEP_RATE: f64 = 1.5;
/// The most sub-steps of one interval of the drive.
const MOST_SUBSTEPS: usize = 100_000;

/// A run of the rig: at each sample of the drive, the damper's force.
#[derive(Debug, Clone)]
pub struct Run {
    /// The drive.
    pub drive: Drive,
    /// The damper's force at each sample [N].
    pub force: Vec<f64>,
}

impl Damper {
    fn model(&self) -> &dyn Hysteretic {
        match self {
            Self::Spencer(d) => d,
            Self::BoucWen(d) => d,
            Self::MrValve(d) => d,
        }
    }
}

/// The damper's force along `drive` from rest at its first sample, up to sample `until`
/// (the states are carried from the first sample, so a segment's force is the one the whole
/// run gives there).
pub fn run(damper: &Damper, drive: &Drive, until: usize) -> Vec<f64> {
    run_with(damper, drive, until, &schedule(damper, drive, STEP_RATE))
}

/// The sub-steps of each interval of `drive` for `damper` at `h λ <= rate`. A fit keeps its
/// start's schedule, so that its residuals change smoothly with the keys (a sub-step more or
/// less would move them by its integration error).
pub fn schedule(damper: &Damper, drive: &Drive, rate: f64) -> Vec<u32> {
    let d = damper.model();
    let xd = &drive.velocity;
    (0..drive.time.len().saturating_sub(1))
        .map(|i| {
            let h = drive.time[i + 1] - drive.time[i];
            let fastest = d.stiffness(xd[i].abs().max(xd[i + 1].abs()));
            ((h * fastest / rate).ceil() as usize).clamp(1, MOST_SUBSTEPS) as u32
        })
        .collect()
}

/// [`run`] on a given schedule of sub-steps.
pub fn run_with(damper: &Damper, drive: &Drive, until: usize, schedule: &[u32]) -> Vec<f64> {
    // Each model's pass compiled for it: its rates inline into the Runge-Kutta stages.
    match damper {
        Damper::Spencer(d) => pass(d, drive, until, schedule),
        Damper::BoucWen(d) => pass(d, drive, until, schedule),
        Damper::MrValve(d) => pass(d, drive, until, schedule),
    }
}

/// [`run_with`] for one model.
fn pass<D: Hysteretic>(d: &D, drive: &Drive, until: usize, schedule: &[u32]) -> Vec<f64> {
    let n = drive.time.len().min(until.max(1));
    let mut force = Vec::with_capacity(n);
    let (x, xd, v) = (&drive.displacement, &drive.velocity, &drive.voltage);
    let mut s = d.at_rest(x[0], v[0]);
    force.push(d.force(&s, x[0], xd[0]));
    for i in 0..n.saturating_sub(1) {
        let h = drive.time[i + 1] - drive.time[i];
        let steps = schedule.get(i).copied().unwrap_or(1).max(1) as usize;
        let k = h / steps as f64;
        let at = |f: f64| {
            (
                x[i] + f * (x[i + 1] - x[i]),
                xd[i] + f * (xd[i + 1] - xd[i]),
                v[i] + f * (v[i + 1] - v[i]),
            )
        };
        let df = 1.0 / steps as f64;
        let mut start = at(0.0);
        for j in 0..steps {
            let f0 = j as f64 * df;
            let end = if j + 1 == steps {
                (x[i + 1], xd[i + 1], v[i + 1])
            } else {
                at(f0 + df)
            };
            s = rk4_step(d, &s, k, [start, at(f0 + 0.5 * df), end]);
            start = end;
        }
        force.push(d.force(&s, x[i + 1], xd[i + 1]));
    }
    force
}

/// How far a force is from a measured one over a segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Errors {
    /// The segment, as fractions of the record.
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// The root-mean-square error [N].
    pub rmse: f64,
    /// The RMSE over the measured force's range [-].
    pub nrmse: f64,
    /// `1 - Σ(F - F_m)² / Σ(F_m - mean F_m)²` [-].
    pub r2: f64,
}

/// The errors of `force` against `measured` over the fractions `(from, to)` of the samples.
pub fn errors(force: &[f64], measured: &[f64], (from, to): (f64, f64)) -> Errors {
    let n = measured.len().min(force.len());
    let (a, b) = segment(n, (from, to));
    let m = &measured[a..b];
    let f = &force[a..b];
    let count = m.len().max(1) as f64;
    let mean = m.iter().sum::<f64>() / count;
    let ss_res: f64 = f.iter().zip(m).map(|(f, m)| (f - m).powi(2)).sum();
    let ss_tot: f64 = m.iter().map(|m| (m - mean).powi(2)).sum();
    let (lo, hi) = m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let rmse = (ss_res / count).sqrt();
    Errors {
        from,
        to,
        rmse,
        nrmse: rmse / (hi - lo),
        r2: 1.0 - ss_res / ss_tot,
    }
}

/// The sample indices `[a, b)` of the fractions `(from, to)` of `n` samples.
pub fn segment(n: usize, (from, to): (f64, f64)) -> (usize, usize) {
    let at = |f: f64| ((f.clamp(0.0, 1.0) * n as f64).round() as usize).min(n);
    (at(from), at(to).max(at(from)))
}

/// One cycle of a periodic drive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cycle {
    /// The largest force over the cycle [N].
    pub force_max: f64,
    /// The least force over the cycle [N].
    pub force_min: f64,
    /// `∮F dx` [J]: the energy the damper takes per cycle.
    pub work: f64,
}

/// The cycles of a periodic drive of `per_cycle` samples.
pub fn cycles(drive: &Drive, force: &[f64], per_cycle: usize) -> Vec<Cycle> {
    let x = &drive.displacement;
    (0..force.len() / per_cycle.max(1))
        .map(|c| {
            let (a, b) = (c * per_cycle, ((c + 1) * per_cycle).min(force.len() - 1));
            let f = &force[a..=b];
            Cycle {
                force_max: f.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                force_min: f.iter().copied().fold(f64::INFINITY, f64::min),
                work: (a..b)
                    .map(|i| 0.5 * (force[i] + force[i + 1]) * (x[i + 1] - x[i]))
                    .sum(),
            }
        })
        .collect()
}

/// A rig file read, its damper built and its drive sampled.
#[derive(Debug, Clone)]
pub struct Rig {
    /// The file as parsed.
    pub spec: RigSpec,
    /// The damper built from it.
    pub damper: Damper,
    /// The drive.
    pub drive: Drive,
}

impl Rig {
    /// Read a rig file (a record's file relative to it).
    pub fn load(path: &std::path::Path) -> Result<Self, touchdown_scenario::Error> {
        let text = touchdown_scenario::read(path)?;
        let dir = path.parent().unwrap_or(std::path::Path::new("."));
        Self::from_toml(&text, dir).map_err(|e| e.in_file(path))
    }

    /// A rig from its TOML text, a record read relative to `dir`.
    pub fn from_toml(text: &str, dir: &std::path::Path) -> Result<Self, touchdown_scenario::Error> {
        let table: toml::Table = touchdown_scenario::from_toml(text)?;
        if table.contains_key("aircraft") && !table.contains_key("drive") {
            return Err(touchdown_scenario::Error::Syntax {
                key: "aircraft".into(),
                message: "this is a landing scenario (it has [aircraft] and no [drive]): run it \
                          with `touchdown run`"
                    .into(),
            });
        }
        let spec: RigSpec = touchdown_scenario::from_toml(text)?;
        let damper = spec.damper.build()?;
        let drive = Drive::of(&spec.drive, dir)?;
        Ok(Self {
            spec,
            damper,
            drive,
        })
    }

    /// The damper's force at every sample of the drive.
    pub fn force(&self) -> Vec<f64> {
        run(&self.damper, &self.drive, usize::MAX)
    }
}

/// A segment `A:B` of a record, as fractions in `[0, 1]`; `what` names it in a refusal.
pub fn parse_segment(text: &str, what: &str) -> Result<(f64, f64), touchdown_scenario::Error> {
    let bad = || touchdown_scenario::Error::Syntax {
        key: what.to_string(),
        message: format!(
            "{text:?}: give FROM:TO, fractions of the record with 0 <= FROM < TO <= 1"
        ),
    };
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if (0.0..1.0).contains(&a) && b > a && b <= 1.0 {
        Ok((a, b))
    } else {
        Err(bad())
    }
}
