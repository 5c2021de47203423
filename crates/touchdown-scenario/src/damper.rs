//! `[damper]`: a damper with internal state in the strut, in place of the valve's force: a
//! model's keys as a rig file gives them, and the range its voltage is commanded over.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use touchdown_core::ParamError;
use touchdown_damper::{BoucWen, SPENCER_1997, Spencer, SpencerParams, StrutDamper, VoltageRange};

use crate::ScenarioValve;

/// Spencer's parameters as the file gives them (the preset's where absent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpencerKeys {
    /// See the model's parameter of this name (SI units).
    pub c0a: f64,
    /// See `c0a`.
    pub c0b: f64,
    /// See `c0a`.
    pub k0: f64,
    /// See `c0a`.
    pub c1a: f64,
    /// See `c0a`.
    pub c1b: f64,
    /// See `c0a`.
    pub k1: f64,
    /// See `c0a`.
    pub x0: f64,
    /// See `c0a`.
    pub alpha_a: f64,
    /// See `c0a`.
    pub alpha_b: f64,
    /// See `c0a`.
    pub gamma: f64,
    /// See `c0a`.
    pub beta: f64,
    /// See `c0a`.
    pub a: f64,
    /// See `c0a`.
    pub n: f64,
    /// See `c0a`.
    pub eta: f64,
}

impl Default for SpencerKeys {
    fn default() -> Self {
        let p = SPENCER_1997;
        Self {
            c0a: p.c0a,
            c0b: p.c0b,
            k0: p.k0,
            c1a: p.c1a,
            c1b: p.c1b,
            k1: p.k1,
            x0: p.x0,
            alpha_a: p.alpha_a,
            alpha_b: p.alpha_b,
            gamma: p.gamma,
            beta: p.beta,
            a: p.a,
            n: p.n,
            eta: p.eta,
        }
    }
}

/// The plain Bouc-Wen damper's parameters; every key is needed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoucWenKeys {
    /// See the model's parameter of this name (SI units).
    pub c0a: f64,
    /// See `c0a`.
    pub c0b: f64,
    /// See `c0a`.
    pub k0: f64,
    /// See `c0a`.
    #[serde(default)]
    pub x0: f64,
    /// See `c0a`.
    pub alpha_a: f64,
    /// See `c0a`.
    pub alpha_b: f64,
    /// See `c0a`.
    pub gamma: f64,
    /// See `c0a`.
    pub beta: f64,
    /// See `c0a`.
    pub a: f64,
    /// See `c0a`.
    pub n: f64,
    /// See `c0a`.
    pub eta: f64,
}

impl SpencerKeys {
    /// The model, its parameters checked.
    pub fn build(&self) -> Result<Spencer, ParamError> {
        let k = self;
        Spencer::new(SpencerParams {
            c0a: k.c0a,
            c0b: k.c0b,
            k0: k.k0,
            c1a: k.c1a,
            c1b: k.c1b,
            k1: k.k1,
            x0: k.x0,
            alpha_a: k.alpha_a,
            alpha_b: k.alpha_b,
            gamma: k.gamma,
            beta: k.beta,
            a: k.a,
            n: k.n,
            eta: k.eta,
        })
    }
}

impl BoucWenKeys {
    /// The model, its parameters checked.
    pub fn build(&self) -> Result<BoucWen, ParamError> {
        let k = self;
        BoucWen {
            c0a: k.c0a,
            c0b: k.c0b,
            k0: k.k0,
            x0: k.x0,
            alpha_a: k.alpha_a,
            alpha_b: k.alpha_b,
            gamma: k.gamma,
            beta: k.beta,
            a: k.a,
            n: k.n,
            eta: k.eta,
        }
        .checked()
    }
}

/// The model of a `[damper]` section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum HystereticSpec {
    /// Spencer's modified Bouc-Wen model; every key defaults to the `spencer-1997` preset.
    Spencer(SpencerKeys),
    /// The plain Bouc-Wen damper.
    BoucWen(BoucWenKeys),
}

/// How the control law's command sets the voltage: `voltage_min` [V] (default 0) with no
/// command, `voltage_max` [V] at `full_yield_stress` [Pa], linear between.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VoltageKeys {
    /// The voltage with no command [V].
    #[serde(default)]
    pub voltage_min: f64,
    /// The voltage at full command [V].
    pub voltage_max: f64,
    /// The command that sets `voltage_max` [Pa].
    pub full_yield_stress: f64,
}

/// `[damper]`: the model and its voltage range in one table (`model = "spencer"` or
/// `"bouc-wen"`, the model's keys, `voltage_min`, `voltage_max`, `full_yield_stress`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamperSection {
    /// The model.
    pub model: HystereticSpec,
    /// Its voltage range.
    pub voltage: VoltageKeys,
}

/// The voltage range's keys, split from the model's.
const VOLTAGE_KEYS: [&str; 3] = ["voltage_min", "voltage_max", "full_yield_stress"];

impl<'de> Deserialize<'de> for DamperSection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut model = toml::Table::deserialize(d)?;
        let mut voltage = toml::Table::new();
        for key in VOLTAGE_KEYS {
            if let Some(v) = model.remove(key) {
                voltage.insert(key.into(), v);
            }
        }
        // The message alone: the scenario's reader locates it.
        let bad = |e: toml::de::Error| D::Error::custom(e.message().trim().to_string());
        Ok(Self {
            model: HystereticSpec::deserialize(toml::Value::Table(model)).map_err(bad)?,
            voltage: VoltageKeys::deserialize(toml::Value::Table(voltage)).map_err(bad)?,
        })
    }
}

impl Serialize for DamperSection {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error as _;
        let table = |v: toml::Value| match v {
            toml::Value::Table(t) => Ok(t),
            _ => Err(S::Error::custom("a damper section serialises as a table")),
        };
        let mut out = table(toml::Value::try_from(self.model).map_err(S::Error::custom)?)?;
        out.extend(table(
            toml::Value::try_from(self.voltage).map_err(S::Error::custom)?,
        )?);
        out.serialize(s)
    }
}

impl DamperSection {
    /// The damper as the strut's hydraulic part, its parameters and range checked (an error
    /// names the parameter).
    pub fn build(&self) -> Result<ScenarioValve, ParamError> {
        let k = self.voltage;
        let range = VoltageRange {
            voltage_min: k.voltage_min,
            voltage_max: k.voltage_max,
            full_yield_stress: k.full_yield_stress,
        }
        .checked()?;
        Ok(match self.model {
            HystereticSpec::Spencer(m) => {
                ScenarioValve::Spencer(StrutDamper::new(m.build()?, range))
            }
            HystereticSpec::BoucWen(m) => {
                ScenarioValve::BoucWen(StrutDamper::new(m.build()?, range))
            }
        })
    }
}
