//! Switching surfaces: where a law's command jumps with the measurement (a sign, a
//! threshold), so that a sample within the integration's resolution of one decides a branch
//! the integration does not resolve.

use touchdown_core::Measurement;

/// A measured quantity a law compares with a threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// The stroke `s` [m].
    Stroke,
    /// The stroke rate `ṡ` [m/s].
    StrokeRate,
    /// The sprung mass's velocity [m/s].
    UpperVelocity,
    /// The unsprung mass's velocity [m/s].
    LowerVelocity,
}

impl Quantity {
    fn of(self, m: &Measurement) -> f64 {
        match self {
            Quantity::Stroke => m.stroke,
            Quantity::StrokeRate => m.stroke_rate,
            Quantity::UpperVelocity => m.upper_velocity,
            Quantity::LowerVelocity => m.lower_velocity,
        }
    }

    fn set(self, m: &mut Measurement, value: f64) {
        match self {
            Quantity::Stroke => m.stroke = value,
            Quantity::StrokeRate => m.stroke_rate = value,
            Quantity::UpperVelocity => m.upper_velocity = value,
            Quantity::LowerVelocity => m.lower_velocity = value,
        }
    }
}

/// A change of the command across a surface by more than this fraction of the law's largest
/// command is a jump. A continuous law moves by its slope times the resolution across it,
/// orders of magnitude less at any tolerance a study uses.
pub const JUMP_FRACTION: f64 = 0.01;

/// Whether `command` jumps across one of `surfaces` (each a quantity and the value at which the
/// law switches on it) that lies within `resolution` of `m`: the commands at the resolution's
/// distance either side of the surface, the other quantities as measured, differ by more than
/// [`JUMP_FRACTION`] of `max` [Pa]. A quantity of zero (or NaN) resolution is exact and
/// decides nothing.
pub fn jumps_near(
    command: impl Fn(&Measurement) -> f64,
    m: &Measurement,
    resolution: &Measurement,
    surfaces: &[(Quantity, f64)],
    max: f64,
) -> bool {
    surfaces.iter().any(|&(quantity, at)| {
        let r = quantity.of(resolution);
        // `!(a <= b)` rather than `a > b`: a NaN resolution or measurement decides nothing.
        if !(r > 0.0 && (quantity.of(m) - at).abs() <= r) {
            return false;
        }
        let side = |value: f64| {
            let mut probe = *m;
            quantity.set(&mut probe, value);
            command(&probe)
        };
        (side(at - r) - side(at + r)).abs() > JUMP_FRACTION * max
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(stroke: f64, rate: f64) -> Measurement {
        Measurement {
            stroke,
            stroke_rate: rate,
            upper_velocity: 1.0,
            lower_velocity: 1.0,
            ..Measurement::default()
        }
    }

    /// A law that switches from 0 to 1000 Pa at a stroke of 0.28 m.
    fn step_law(m: &Measurement) -> f64 {
        if m.stroke >= 0.28 { 1000.0 } else { 0.0 }
    }

    /// A law linear in the rate, continuous across its surface at ṡ = 0.
    fn ramp_law(m: &Measurement) -> f64 {
        500.0 + 100.0 * m.stroke_rate
    }

    #[test]
    fn a_jump_within_the_resolution_decides_and_one_beyond_it_does_not() {
        let res = at(1e-5, 1e-4);
        let surfaces = [(Quantity::Stroke, 0.28), (Quantity::StrokeRate, 0.0)];
        assert!(jumps_near(
            step_law,
            &at(0.279_995, 0.1),
            &res,
            &surfaces,
            1000.0
        ));
        assert!(jumps_near(
            step_law,
            &at(0.280_003, 0.1),
            &res,
            &surfaces,
            1000.0
        ));
        assert!(!jumps_near(
            step_law,
            &at(0.279_9, 0.1),
            &res,
            &surfaces,
            1000.0
        ));
        // An exact stroke decides nothing, wherever it is.
        assert!(!jumps_near(
            step_law,
            &at(0.28, 0.1),
            &at(0.0, 1e-4),
            &surfaces,
            1000.0
        ));
    }

    #[test]
    fn a_continuous_law_near_its_surface_does_not_jump() {
        let res = at(1e-5, 1e-4);
        let surfaces = [(Quantity::StrokeRate, 0.0)];
        assert!(!jumps_near(
            ramp_law,
            &at(0.1, 5e-5),
            &res,
            &surfaces,
            1000.0
        ));
        assert!(!jumps_near(
            ramp_law,
            &at(0.1, f64::NAN),
            &res,
            &surfaces,
            1000.0
        ));
    }
}
