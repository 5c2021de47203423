//! Dampers with internal state, as MR damper testing characterises them: a force that depends
//! on the displacement `x`, the velocity `ẋ`, the command voltage `v` and states that carry
//! the hysteresis (`z`), the fluid's inner motion (`y`) and the coil's lag (`u`).
//!
//! - [`BoucWen`]: `F = c0 ẋ + k0 (x - x0) + α z`, `ż = -γ |ẋ| z |z|^(n-1) - β ẋ |z|^n + A ẋ`;
//! - [`Spencer`]: the modified Bouc-Wen model of Spencer, Dyke, Sain and Carlson (1997,
//!   J. Eng. Mech. 123(3) 230-238): `F = c1 ẏ + k1 (x - x0)`,
//!   `ẏ = (α z + c0 ẋ + k0 (x - y)) / (c0 + c1)`,
//!   `ż = -γ |ẋ - ẏ| z |z|^(n-1) - β (ẋ - ẏ) |z|^n + A (ẋ - ẏ)`.
//!
//! In both `α`, `c0` (and `c1`) are linear in the filtered voltage `u`, `u̇ = -η (u - v)`, so
//! `α = αa + αb u`. Parameters in SI: N, m, s, V.

mod bouc_wen;
mod spencer;
mod strut;

pub use bouc_wen::BoucWen;
pub use spencer::{SPENCER_1997, Spencer, SpencerParams};
pub use strut::{StrutDamper, VoltageRange};

/// The internal states of a damper: `[z, y, u]` (a model uses those it has; `y` is Spencer's).
pub type States = [f64; 3];

/// The index of `z`, the hysteretic displacement [m].
pub const Z: usize = 0;
/// The index of `y`, Spencer's inner displacement [m].
pub const Y: usize = 1;
/// The index of `u`, the filtered voltage [V].
pub const U: usize = 2;

/// A damper with internal state, driven by its displacement, velocity and voltage.
pub trait Hysteretic {
    /// The states at rest at displacement `x` [m] under voltage `v` [V]: `z = 0`, `y = x`,
    /// `u = v`.
    fn at_rest(&self, x: f64, v: f64) -> States {
        [0.0, x, v]
    }

    /// The states' rates at displacement `x` [m], velocity `xd` [m/s] and voltage `v` [V].
    fn rates(&self, s: &States, x: f64, xd: f64, v: f64) -> States {
        let (w, yd) = self.drive(s, x, xd);
        let [gamma, beta, a, n] = self.hysteresis();
        [
            hysteresis_rate(s[Z], w, gamma, beta, a, n),
            yd,
            self.filter_rate(s[U], v),
        ]
    }

    /// The velocity `w` [m/s] the hysteresis is driven by (`ż = w (A - ...)`) and the inner
    /// displacement's rate `ẏ` [m/s], from one evaluation of the model's inner motion: `(ẋ, 0)`
    /// for Bouc-Wen, `(ẋ - ẏ, ẏ)` for Spencer.
    fn drive(&self, s: &States, x: f64, xd: f64) -> (f64, f64);

    /// The filtered voltage's rate `u̇ = -η (u - v)` [V/s] at `u` under voltage `v` [V].
    fn filter_rate(&self, u: f64, v: f64) -> f64;

    /// The force [N] (positive resisting extension `x > 0`).
    fn force(&self, s: &States, x: f64, xd: f64) -> f64;

    /// [`Hysteretic::force`] with the inner displacement's rate `yd` [m/s] known from
    /// [`Hysteretic::drive`] at the same point.
    fn force_driven(&self, s: &States, x: f64, xd: f64, yd: f64) -> f64 {
        let _ = yd;
        self.force(s, x, xd)
    }

    /// The force's rate [N/s] along the motion, at states `s` with rates `sd`, displacement
    /// `x`, velocity `xd` and acceleration `xdd` [m/s²]; `None` where the model does not give
    /// it in closed form (an integrator then differences its force).
    fn force_rate(&self, s: &States, sd: &States, x: f64, xd: f64, xdd: f64) -> Option<f64> {
        let _ = (s, sd, x, xd, xdd);
        None
    }

    /// The bound of `|z|` [m]: `(A / (β + γ))^(1/n)` where `β + γ > 0`.
    fn z_bound(&self) -> f64;

    /// The fastest rate of the states at velocity `xd` [m/s] [1/s]: how finely a fixed-step
    /// integration must step.
    fn stiffness(&self, xd: f64) -> f64;

    /// The velocity `w` [m/s] the hysteresis is driven by ([`Hysteretic::drive`]).
    fn hysteresis_velocity(&self, s: &States, x: f64, xd: f64) -> f64 {
        self.drive(s, x, xd).0
    }

    /// The hysteresis's `[γ, β, A, n]`.
    fn hysteresis(&self) -> [f64; 4];
}

/// The evolution `ż` of the Bouc-Wen hysteresis at relative velocity `w` [m/s].
#[inline]
pub(crate) fn hysteresis_rate(z: f64, w: f64, gamma: f64, beta: f64, a: f64, n: f64) -> f64 {
    let az = z.abs();
    // n = 2, the usual value, without powf.
    let square = n.to_bits() == 2.0_f64.to_bits();
    let power = if square { az * az } else { az.powf(n) };
    let lower = if square { az } else { az.powf(n - 1.0) };
    -gamma * w.abs() * z * lower - beta * w * power + a * w
}

/// `v^e` for `v >= 0`, without `powf` for the exponents of `n = 2` (a rig's schedule asks at
/// every sample).
#[inline]
pub(crate) fn power(v: f64, e: f64) -> f64 {
    if e.to_bits() == 1.0_f64.to_bits() {
        v
    } else if e.to_bits() == 0.5_f64.to_bits() {
        v.sqrt()
    } else {
        v.powf(e)
    }
}

/// The bound of `|z|` for `A`, `β + γ` and `n`.
pub(crate) fn bound(a: f64, beta: f64, gamma: f64, n: f64) -> f64 {
    if beta + gamma > 0.0 {
        power(a / (beta + gamma), 1.0 / n)
    } else {
        f64::INFINITY
    }
}

/// One fixed step `h` [s] of the classical Runge-Kutta method on a damper's states, the drive
/// at the step's start, middle and end given (displacement, velocity, voltage).
pub fn rk4_step<D: Hysteretic + ?Sized>(
    damper: &D,
    s: &States,
    h: f64,
    drive: [(f64, f64, f64); 3],
) -> States {
    let add = |a: &States, b: &States, k: f64| [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]];
    let [(x0, v0, u0), (xm, vm, um), (x1, v1, u1)] = drive;
    let k1 = damper.rates(s, x0, v0, u0);
    let k2 = damper.rates(&add(s, &k1, h / 2.0), xm, vm, um);
    let k3 = damper.rates(&add(s, &k2, h / 2.0), xm, vm, um);
    let k4 = damper.rates(&add(s, &k3, h), x1, v1, u1);
    let mut out = *s;
    for i in 0..3 {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// A Bouc-Wen damper of the same size as Spencer's preset.
    pub(crate) fn bouc_wen() -> BoucWen {
        BoucWen {
            c0a: 2.1e3,
            c0b: 3.5e2,
            k0: 4.69e3,
            x0: 0.0,
            alpha_a: 1.4e4,
            alpha_b: 6.95e4,
            gamma: 3.63e6,
            beta: 3.63e6,
            a: 301.0,
            n: 2.0,
            eta: 190.0,
        }
        .checked()
        .unwrap()
    }

    /// A sine drive `x = X sin ωt` at voltage `v`, stepped at `h` for `cycles`: the samples
    /// `(t, x, ẋ, F, z)`.
    fn sine(
        d: &dyn Hysteretic,
        amplitude: f64,
        frequency: f64,
        v: f64,
        cycles: f64,
        h: f64,
    ) -> Vec<(f64, f64, f64, f64, f64)> {
        let w = std::f64::consts::TAU * frequency;
        let at = |t: f64| (amplitude * (w * t).sin(), amplitude * w * (w * t).cos(), v);
        let mut s = d.at_rest(0.0, v);
        let steps = (cycles / frequency / h).round() as usize;
        let mut out = Vec::with_capacity(steps + 1);
        for i in 0..=steps {
            let t = i as f64 * h;
            let (x, xd, _) = at(t);
            out.push((t, x, xd, d.force(&s, x, xd), s[Z]));
            s = rk4_step(d, &s, h, [at(t), at(t + h / 2.0), at(t + h)]);
        }
        out
    }

    #[test]
    fn the_preset_is_the_papers_table_in_si() {
        let p = SPENCER_1997;
        // 21.0 N s/cm = 2100 N s/m; 363 cm⁻² = 3.63e6 m⁻²; 14.3 cm = 0.143 m.
        assert_relative_eq!(p.c0a, 2100.0);
        assert_relative_eq!(p.gamma, 3.63e6);
        assert_relative_eq!(p.x0, 0.143);
        assert_relative_eq!(p.alpha_b, 69_500.0);
        let d = Spencer::new(p).unwrap();
        // (A / (β + γ))^(1/2) = sqrt(301 / 7.26e6) = 6.439 mm.
        assert_relative_eq!(
            d.z_bound(),
            (301.0_f64 / 7.26e6).sqrt(),
            max_relative = 1e-12
        );
        assert!(Spencer::new(SpencerParams { eta: 0.0, ..p }).is_err());
    }

    #[test]
    fn a_stronger_field_takes_more_force_and_more_work() {
        // Spencer's Fig. 5 regime: 2.5 Hz, 1.5 cm: the force rises with the voltage.
        let d = Spencer::new(SPENCER_1997).unwrap();
        let peak = |v: f64| {
            sine(&d, 0.015, 2.5, v, 3.0, 1e-5)
                .iter()
                .skip(80_000)
                .fold(0.0_f64, |m, s| m.max(s.3.abs()))
        };
        let (off, on) = (peak(0.0), peak(2.25));
        assert!(on > 2.0 * off, "{off} N at 0 V, {on} N at 2.25 V");
        // The paper's damper is a 3 kN one: its largest force at 2.25 V is of that order.
        assert!((1.0e3..4.0e3).contains(&on), "{on}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

        /// Over amplitudes of 2 to 20 mm, frequencies of 0.5 to 5 Hz and voltages of 0 to 2.5
        /// V, both models: the loop's area (the shoelace of its (x, F) points over the last
        /// cycle) is the work `∫F ẋ dt` over it, positive (the damper dissipates); `|z|` stays
        /// within its bound; the force is continuous (halving the step halves the largest
        /// change of the force between samples, the start's steep rise of `z` included).
        #[test]
        fn the_loop_is_the_work_z_is_bounded_and_the_force_continuous(
            amplitude in 0.002_f64..0.02,
            frequency in 0.5_f64..5.0,
            v in 0.0_f64..2.5,
            spencer in proptest::bool::ANY,
        ) {
            let s = Spencer::new(SPENCER_1997).unwrap();
            let b = bouc_wen();
            let d: &dyn Hysteretic = if spencer { &s } else { &b };
            let h = 1e-5;
            let samples = sine(d, amplitude, frequency, v, 4.0, h);
            let per_cycle = (1.0 / frequency / h).round() as usize;
            let last = &samples[samples.len() - 1 - per_cycle..];
            let shoelace: f64 = last
                .windows(2)
                .map(|w| 0.5 * (w[0].3 + w[1].3) * (w[1].1 - w[0].1))
                .sum();
            let work: f64 = last
                .windows(2)
                .map(|w| 0.5 * (w[0].3 * w[0].2 + w[1].3 * w[1].2) * h)
                .sum();
            prop_assert!(work > 0.0, "work {work}");
            prop_assert!((shoelace - work).abs() <= 1e-3 * work, "loop {shoelace} against work {work}");
            let bound = d.z_bound();
            for p in &samples {
                prop_assert!(p.4.abs() <= bound * (1.0 + 1e-9), "z {} beyond {bound}", p.4);
            }
            let jump = |h: f64| {
                sine(d, amplitude, frequency, v, 0.5, h)
                    .windows(2)
                    .fold(0.0_f64, |m, w| m.max((w[1].3 - w[0].3).abs()))
            };
            let (coarse, fine) = (jump(2e-5), jump(1e-5));
            prop_assert!(fine <= 0.6 * coarse, "{fine} N at 1e-5 s against {coarse} N at 2e-5 s");
        }
    }
}
