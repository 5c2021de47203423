//! What a landing's numbers alone do not say: the impacts at the stops and the warnings an
//! engineer must read before signing a result (a bottoming first of all).

use touchdown_core::Value;

use crate::{EventKind, Metrics};

/// A stop of the strut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stop {
    /// Fully extended, `s = 0`.
    Top,
    /// Fully compressed, `s = S_tot`.
    Bottom,
}

impl Stop {
    /// `"top"` or `"bottom"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Top => "top",
            Self::Bottom => "bottom",
        }
    }
}

/// An impact at a stop. The stops are rigid, so the impact is an impulse: the relative
/// motion of the masses stops in no time, and its kinetic energy is lost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Time [s].
    pub time: f64,
    /// The stop.
    pub stop: Stop,
    /// Stroke rate just before [m/s]: positive into the bottom stop, negative into the top.
    pub relative_velocity: f64,
    /// The impulse each mass receives, `m_r |ṡ|` with `m_r = m_u m_l / (m_u + m_l)` [N·s].
    pub impulse: f64,
    /// Kinetic energy of the relative motion lost, `½ m_r ṡ²` [J].
    pub energy_lost: f64,
}

/// A top-out faster than this is reported as hard [m/s]: a sixth of the reference sink speed.
/// This is the project's choice, not a regulation's: recoil damping is meant to bring the
/// strut back to full extension slowly, and a rigid stop met faster throws the unsprung mass
/// off the ground. The seed's gear, whose recoil is barely damped, tops out at about 2 m/s and
/// bounces; this warning says so.
pub const HARD_TOP_OUT_SPEED: f64 = 0.5;

/// An energy residual above this fraction of the touch-down energy is reported [-].
pub const RESIDUAL_WARNING: f64 = 1.0e-6;

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WarningKind {
    /// The strut reached its bottom stop.
    Bottomed,
    /// The strut reached its top stop faster than [`HARD_TOP_OUT_SPEED`].
    HardTopOut,
    /// The tyre left the ground after touch-down.
    Bounce,
    /// The energy account closes only to more than [`RESIDUAL_WARNING`].
    EnergyResidual,
    /// The first compression stroke ended on the bottom stop, so the efficiency is not that of
    /// a metered stroke.
    EfficiencyOnStop,
}

impl WarningKind {
    /// The kind's key in result files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Bottomed => "bottomed",
            Self::HardTopOut => "hard-top-out",
            Self::Bounce => "bounce",
            Self::EnergyResidual => "energy-residual",
            Self::EfficiencyOnStop => "efficiency-on-stop",
        }
    }
}

/// A warning: its kind, when, and what it means.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// What it is about.
    pub kind: WarningKind,
    /// When it happened [s] (the end of the run for the energy residual).
    pub time: f64,
    /// One sentence for the reader.
    pub message: String,
}

/// An arrival at a stop: when, which, and the stroke rate into it [m/s] (positive into the
/// bottom stop, negative into the top), with the impulse of a rigid stop's impact.
struct Arrival {
    time: f64,
    stop: Stop,
    rate: f64,
    impulse: Option<f64>,
}

/// Every arrival at a stop: a rigid stop's impacts, or an elastic stop's contacts (whose
/// event carries the rate at contact).
fn arrivals(events: &[crate::Event], impacts: &[Impact]) -> Vec<Arrival> {
    if !impacts.is_empty() {
        return impacts
            .iter()
            .map(|i| Arrival {
                time: i.time,
                stop: i.stop,
                rate: i.relative_velocity,
                impulse: Some(i.impulse),
            })
            .collect();
    }
    events
        .iter()
        .filter_map(|e| {
            let stop = match e.kind {
                EventKind::Bottoming => Stop::Bottom,
                EventKind::TopOut => Stop::Top,
                _ => return None,
            };
            Some(Arrival {
                time: e.time,
                stop,
                rate: e.stroke_rate,
                impulse: None,
            })
        })
        .collect()
}

/// The warnings of a landing, in time order.
pub(crate) fn warnings(
    metrics: &Metrics,
    events: &[crate::Event],
    impacts: &[Impact],
    duration: f64,
) -> Vec<Warning> {
    let mut out = Vec::new();
    let arrivals = arrivals(events, impacts);
    let load = |a: &Arrival| match a.impulse {
        Some(impulse) => format!("an impulse of {} N·s, then", Value(impulse)),
        None => "into its elastic stop;".to_string(),
    };
    if let Some(first) = arrivals.iter().find(|a| a.stop == Stop::Bottom) {
        let count = arrivals.iter().filter(|a| a.stop == Stop::Bottom).count();
        out.push(Warning {
            kind: WarningKind::Bottomed,
            time: first.time,
            message: format!(
                "the strut bottomed at t = {} s at {} m/s ({count} time{}): {} the strut \
                 carries up to {} N on its stop",
                Value(first.time),
                Value(first.rate),
                if count == 1 { "" } else { "s" },
                load(first),
                Value(metrics.strut_force_peak),
            ),
        });
        if metrics.first_stroke_end.is_some_and(|t| t >= first.time) {
            let efficiency = metrics
                .efficiency
                .map_or("-".to_string(), |e| Value(e).to_string());
            let message = match first.impulse {
                Some(_) => format!(
                    "the first stroke ended on the bottom stop: the efficiency {efficiency} is \
                     not that of a metered stroke, and the peak strut force of that stroke \
                     leaves out the load on the stop"
                ),
                None => format!(
                    "the first stroke went into the elastic bottom stop: the efficiency \
                     {efficiency} and the stroke's peak strut force hold the stop's force, not \
                     a metered stroke's alone"
                ),
            };
            out.push(Warning {
                kind: WarningKind::EfficiencyOnStop,
                time: first.time,
                message,
            });
        }
    }
    for top in arrivals
        .iter()
        .filter(|a| a.stop == Stop::Top && -a.rate > HARD_TOP_OUT_SPEED)
    {
        let what = match top.impulse {
            Some(impulse) => format!(": an impulse of {} N·s", Value(impulse)),
            None => " into its elastic stop".to_string(),
        };
        out.push(Warning {
            kind: WarningKind::HardTopOut,
            time: top.time,
            message: format!(
                "the strut topped out at t = {} s at {} m/s (above {HARD_TOP_OUT_SPEED} m/s){what}",
                Value(top.time),
                Value(-top.rate),
            ),
        });
    }
    if let Some(lift_off) = events.iter().find(|e| e.kind == EventKind::LiftOff) {
        out.push(Warning {
            kind: WarningKind::Bounce,
            time: lift_off.time,
            message: format!(
                "the aircraft left the ground at t = {} s after touch-down (a bounce)",
                Value(lift_off.time)
            ),
        });
    }
    if metrics.energy_residual_max > RESIDUAL_WARNING {
        out.push(Warning {
            kind: WarningKind::EnergyResidual,
            time: duration,
            message: format!(
                "the energy account closes only to {} of the touch-down energy (above \
                 {RESIDUAL_WARNING}): tighten simulation.rtol",
                Value(metrics.energy_residual_max)
            ),
        });
    }
    out.sort_by(|a, b| a.time.total_cmp(&b.time));
    out
}
