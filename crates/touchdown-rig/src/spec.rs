//! The rig file: the damper (`[damper]`, a model and its parameters) and its drive (`[drive]`:
//! a sine, a triangle of constant-velocity strokes, or a measured record).

use serde::{Deserialize, Serialize};
use touchdown_damper::{BoucWen, Spencer};
use touchdown_scenario::Error;
pub use touchdown_scenario::{BoucWenKeys, SpencerKeys};

pub use super::valve::MrValveKeys;

/// `[damper]`: a model with internal state and its parameters in SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DamperSpec {
    /// Spencer's modified Bouc-Wen model; every key defaults to the `spencer-1997` preset.
    Spencer(SpencerKeys),
    /// The plain Bouc-Wen damper.
    BoucWen(BoucWenKeys),
    /// The strut's MR valve at the flow of its piston area, its yield stress a line in the
    /// filtered voltage.
    MrValve(MrValveKeys),
}

/// A damper built from its spec.
#[derive(Debug, Clone)]
pub enum Damper {
    /// Spencer's model.
    Spencer(Spencer),
    /// The plain Bouc-Wen damper.
    BoucWen(BoucWen),
    /// The MR valve.
    MrValve(super::valve::ValveDamper),
}

impl DamperSpec {
    /// The damper, its parameters checked (an error names `damper.KEY`).
    pub fn build(&self) -> Result<Damper, Error> {
        // The parameter's name is the first word of the message, and the file's key.
        let bad = |e: touchdown_core::ParamError| {
            let text = e.to_string();
            let name = text.split_whitespace().next().unwrap_or("").to_string();
            Error::Syntax {
                key: format!("damper.{name}"),
                message: text,
            }
        };
        match self {
            Self::Spencer(k) => k.build().map(Damper::Spencer).map_err(bad),
            Self::BoucWen(k) => k.build().map(Damper::BoucWen).map_err(bad),
            Self::MrValve(k) => super::valve::ValveDamper::new(k)
                .map(Damper::MrValve)
                .map_err(bad),
        }
    }
}

/// `[drive]`: what moves the damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DriveSpec {
    /// `x = X sin(2π f t)` at a constant voltage.
    Sine {
        /// Amplitude X [m].
        amplitude: f64,
        /// Frequency f [Hz].
        frequency: f64,
        /// Cycles.
        cycles: f64,
        /// Command voltage [V] (a record: the column of that name).
        #[serde(default)]
        voltage: f64,
    },
    /// Strokes at the constant velocity `4 X f` between `-X` and `X`.
    Triangle {
        /// Amplitude X [m].
        amplitude: f64,
        /// Frequency f [Hz].
        frequency: f64,
        /// Cycles.
        cycles: f64,
        /// Command voltage [V] (a record: the column of that name).
        #[serde(default)]
        voltage: f64,
    },
    /// A measured record: its displacement and voltage drive, its force is compared.
    Record {
        /// The CSV, relative to the rig file.
        file: std::path::PathBuf,
        /// The sampling rate [Hz]: the time is rebuilt from the row index.
        sample_rate: f64,
        /// The columns' names (their units in brackets in the header, `D [cm]`).
        displacement: String,
        /// Command voltage [V] (a record: the column of that name).
        voltage: String,
        /// The measured force's column, if any.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        force: Option<String>,
    },
}

/// A rig file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSpec {
    /// The damper built from it.
    pub damper: DamperSpec,
    /// The drive.
    pub drive: DriveSpec,
}

impl DamperSpec {
    /// Its parameters by name, to read or set (a fit's keys are `damper.NAME`).
    pub fn parameters(&mut self) -> Vec<(&'static str, &mut f64)> {
        match self {
            Self::Spencer(k) => vec![
                ("c0a", &mut k.c0a),
                ("c0b", &mut k.c0b),
                ("k0", &mut k.k0),
                ("c1a", &mut k.c1a),
                ("c1b", &mut k.c1b),
                ("k1", &mut k.k1),
                ("x0", &mut k.x0),
                ("alpha_a", &mut k.alpha_a),
                ("alpha_b", &mut k.alpha_b),
                ("gamma", &mut k.gamma),
                ("beta", &mut k.beta),
                ("a", &mut k.a),
                ("n", &mut k.n),
                ("eta", &mut k.eta),
            ],
            Self::BoucWen(k) => vec![
                ("c0a", &mut k.c0a),
                ("c0b", &mut k.c0b),
                ("k0", &mut k.k0),
                ("x0", &mut k.x0),
                ("alpha_a", &mut k.alpha_a),
                ("alpha_b", &mut k.alpha_b),
                ("gamma", &mut k.gamma),
                ("beta", &mut k.beta),
                ("a", &mut k.a),
                ("n", &mut k.n),
                ("eta", &mut k.eta),
            ],
            Self::MrValve(k) => vec![
                ("hydraulic_area", &mut k.hydraulic_area),
                ("inactive_length", &mut k.inactive_length),
                ("active_length", &mut k.active_length),
                ("gap", &mut k.gap),
                ("diameter", &mut k.diameter),
                ("viscosity", &mut k.viscosity),
                ("yield_stress_a", &mut k.yield_stress_a),
                ("yield_stress_b", &mut k.yield_stress_b),
                ("eta", &mut k.eta),
            ],
        }
    }

    /// The model's name.
    pub fn model(&self) -> &'static str {
        match self {
            Self::Spencer(_) => "spencer",
            Self::BoucWen(_) => "bouc-wen",
            Self::MrValve(_) => "mr-valve",
        }
    }
}
