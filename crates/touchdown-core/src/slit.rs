//! The flow passage a rheology is evaluated on.

use crate::{ParamError, check_positive};

/// A plane slit of width `b`, height (gap) `h` and length `l`, through which a fluid flows
/// along `l`. An annular gap of mean diameter `d` is treated as a slit of width `b = π d`,
/// which holds when `h << d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slit {
    width: f64,
    height: f64,
    length: f64,
    /// `12 l / (b h³)`, kept because every flow evaluation needs it.
    resistance: f64,
    /// `l / h`, kept for the same reason (the yield term `τ l / h`).
    aspect: f64,
}

impl Slit {
    /// A slit of `width` [m], `height` [m] and `length` [m], all positive and finite.
    pub fn new(width: f64, height: f64, length: f64) -> Result<Self, ParamError> {
        Self::from_checked(
            check_positive("slit width", width)?,
            check_positive("slit height", height)?,
            check_positive("slit length", length)?,
        )
    }

    /// The annular gap of mean diameter `diameter` [m] and gap `gap` [m] as a slit of width π d.
    pub fn annulus(diameter: f64, gap: f64, length: f64) -> Result<Self, ParamError> {
        check_positive("valve diameter", diameter)?;
        Self::from_checked(
            std::f64::consts::PI * diameter,
            check_positive("gap", gap)?,
            check_positive("length", length)?,
        )
    }

    /// A slit from positive dimensions, refused when its Poiseuille resistance is not a
    /// finite positive number (a gap or width so small that it overflows, say).
    fn from_checked(width: f64, height: f64, length: f64) -> Result<Self, ParamError> {
        let resistance = 12.0 * length / (width * height.powi(3));
        if !(resistance.is_finite() && resistance > 0.0) {
            return Err(ParamError::NotFinite {
                name: "slit resistance 12 l / (b h³)",
                value: resistance,
            });
        }
        Ok(Self {
            width,
            height,
            length,
            resistance,
            aspect: length / height,
        })
    }

    /// Width `b` [m].
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Height (gap) `h` [m].
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Length `l` along the flow [m].
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Newtonian (Poiseuille) pressure drop per unit viscosity and flow, `12 l / (b h³)`
    /// [Pa / (Pa·s · m³/s)]: `Δp = 12 μ l Q / (b h³)`.
    pub fn poiseuille_resistance(&self) -> f64 {
        self.resistance
    }

    /// Length over height `l / h` [-]: a yield stress τ holds a pressure drop of order `τ l / h`.
    pub fn aspect_ratio(&self) -> f64 {
        self.aspect
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn annulus_is_a_slit_of_width_pi_d() {
        let s = Slit::annulus(0.05, 0.0078, 0.024).unwrap();
        approx::assert_relative_eq!(s.width(), std::f64::consts::PI * 0.05);
        approx::assert_relative_eq!(
            s.poiseuille_resistance(),
            12.0 * 0.024 / (std::f64::consts::PI * 0.05 * 0.0078_f64.powi(3))
        );
        approx::assert_relative_eq!(s.aspect_ratio(), 0.024 / 0.0078);
        assert!(Slit::annulus(0.05, 0.0, 0.024).is_err());
        assert!(Slit::new(1.0, 1.0, f64::NAN).is_err());
        // Positive but so narrow that 12 l / (b h³) overflows.
        assert!(matches!(
            Slit::annulus(1e-300, 1e-5, 0.024),
            Err(ParamError::NotFinite { .. })
        ));
    }
}
