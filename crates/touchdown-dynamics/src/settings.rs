//! Integration settings and the solver's errors.

use touchdown_core::Value;

/// The most history samples a run may ask for (duration / output interval).
const MAX_SAMPLES: f64 = 1.0e6;

/// The smallest `rtol` a solve may ask for.
const MIN_RTOL: f64 = 1e-14;

/// The smallest `atol`: below it no step in double precision can meet it.
const MIN_ATOL: f64 = 1e-15;

/// How a landing is integrated and sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Simulated time from first contact [s].
    pub duration: f64,
    /// Interval of the sampled history [s]; every event point is added to it.
    pub output_interval: f64,
    /// Relative tolerance of the local error [-].
    pub rtol: f64,
    /// Absolute tolerance on displacements [m] and velocities [m/s]; energies get
    /// `atol` times the touch-down energy per metre.
    pub atol: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Bound on accepted plus rejected steps, so no input makes the solve hang.
    pub max_steps: usize,
    /// Bound on located events.
    pub max_events: usize,
    /// The tightest relative tolerance at which a branch-sensitive landing is solved again to
    /// decide its branch (docs/model.md, "Re-decision"); at or above `rtol` none is.
    pub redecide_rtol: f64,
}

/// Each solve of a re-decision tightens `rtol` and `atol` by this factor, down to the floor.
pub const REDECIDE_STEP: f64 = 1e-2;

/// The default floor of the re-decision, [`Settings::redecide_rtol`].
pub const REDECIDE_RTOL: f64 = 1e-10;

impl Settings {
    /// The defaults over `duration` [s]: 1 ms output, `rtol = 1e-6`, `atol = 1e-9`, steps of
    /// at most 50 ms. On the four reference landings every metric is then within 5e-6 of its
    /// value at `rtol = 1e-11` (BENCHMARKS.md, "Tolerances"); `rtol = 1e-7` gets 1e-7 for
    /// about 40 % more right-hand-side evaluations.
    pub fn new(duration: f64) -> Self {
        Self {
            duration,
            output_interval: 1.0e-3,
            rtol: 1.0e-6,
            atol: 1.0e-9,
            max_step: 0.05,
            max_steps: 500_000,
            max_events: 100_000,
            redecide_rtol: REDECIDE_RTOL,
        }
    }

    /// The settings of the next solve of a re-decision: `rtol` and `atol` tightened together
    /// by [`REDECIDE_STEP`], `rtol` to no less than the floor and `atol` to no less than the
    /// smallest it may be. `None` where `rtol` is at the floor already.
    pub fn tightened(&self) -> Option<Self> {
        (self.rtol > self.redecide_rtol).then(|| {
            let rtol = (self.rtol * REDECIDE_STEP).max(self.redecide_rtol);
            let atol = (self.atol * rtol / self.rtol).max(MIN_ATOL);
            Self {
                rtol,
                atol,
                ..*self
            }
        })
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), SolveError> {
        let bad = |name: &'static str, value: f64| Err(SolveError::InvalidSetting { name, value });
        let positive = [
            ("duration", self.duration),
            ("output_interval", self.output_interval),
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("max_step", self.max_step),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return bad(name, value);
            }
        }
        if self.rtol > 0.1 {
            return bad("rtol", self.rtol);
        }
        if self.rtol < MIN_RTOL {
            return bad("rtol", self.rtol);
        }
        if self.atol < MIN_ATOL {
            return bad("atol", self.atol);
        }
        // A million samples (about 130 MB of history) is the most one run keeps.
        if self.duration / self.output_interval > MAX_SAMPLES {
            return bad("output_interval", self.output_interval);
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0);
        }
        if self.max_events == 0 {
            return bad("max_events", 0.0);
        }
        if !(self.redecide_rtol.is_finite() && (MIN_RTOL..=0.1).contains(&self.redecide_rtol)) {
            return bad("redecide_rtol", self.redecide_rtol);
        }
        Ok(())
    }
}

/// Why a landing could not be integrated. Each variant carries the numbers that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolveError {
    /// A setting is out of range.
    #[error("setting {name} is out of range: {}", Value(*value))]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The step size fell below what the time's precision resolves.
    #[error(
        "step size {} s too small at t = {} s (the model is too stiff or discontinuous here)", Value(*step), Value(*time)
    )]
    StepSizeTooSmall {
        /// Time [s].
        time: f64,
        /// Step size [s].
        step: f64,
    },
    /// The step bound was reached before the end.
    #[error(
        "gave up after {steps} steps at t = {} s (raise max_steps or loosen the tolerances)", Value(*time)
    )]
    TooManySteps {
        /// Time [s].
        time: f64,
        /// Steps taken.
        steps: usize,
    },
    /// The wheel's fore-aft motion needs far finer steps than the vertical one.
    #[error(
        "the wheel's fore-aft motion took more than {pieces} steps within one step of the vertical motion at t = {} s: its time scale is far below the landing's (raise spin_up.fore_aft_mass or lower spin_up.fore_aft_damping or fore_aft_stiffness)", Value(*time)
    )]
    ForeAftTooFine {
        /// Time [s].
        time: f64,
        /// The most sub-steps one vertical piece may hold.
        pieces: usize,
    },
    /// Events repeat without time advancing.
    #[error("{events} events at t = {} s without time advancing (event chatter)", Value(*time))]
    EventChatter {
        /// Time [s].
        time: f64,
        /// Events in the burst.
        events: usize,
    },
    /// The event bound was reached before the end.
    #[error("gave up after {events} events at t = {} s (raise max_events)", Value(*time))]
    TooManyEvents {
        /// Time [s].
        time: f64,
        /// Events located.
        events: usize,
    },
    /// The state became NaN or infinite.
    #[error("the state became non-finite at t = {} s", Value(*time))]
    NonFinite {
        /// Time [s].
        time: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From any valid tolerance the re-decision's ladder falls a hundredfold a step to its floor
    /// and stops there, `atol` with `rtol` and never below its least.
    #[test]
    fn the_ladder_reaches_its_floor_and_stops() {
        for (rtol, atol) in [
            (1e-6, 1e-9),
            (0.1, 1.0),
            (1e-3, 1e-15),
            (2e-10, 1e-12),
            (1e-10, 1e-9),
        ] {
            let mut s = Settings {
                rtol,
                atol,
                ..Settings::new(1.0)
            };
            let mut steps = 0;
            while let Some(t) = s.tightened() {
                assert!(t.rtol < s.rtol && t.rtol >= s.redecide_rtol);
                assert!(t.atol <= s.atol && t.atol >= MIN_ATOL);
                assert!(t.validate().is_ok(), "{t:?}");
                s = t;
                steps += 1;
            }
            assert!(
                s.rtol <= s.redecide_rtol && steps <= 5,
                "{rtol}: {steps} steps"
            );
        }
    }
}
