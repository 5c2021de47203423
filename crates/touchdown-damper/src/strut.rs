//! A damper with internal state in a landing gear's strut: the strut's stroke is its
//! displacement, the control law's command its voltage.

use touchdown_core::{Damper, DamperStates, ParamError, check_finite, check_non_negative};

use super::{Hysteretic, States, U, Y, Z, hysteresis_rate};

/// How a control law's command [Pa], a yield stress, sets the damper's voltage: linearly from
/// `voltage_min` at no command to `voltage_max` at `full_yield_stress` and above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoltageRange {
    /// The voltage with the field off [V].
    pub voltage_min: f64,
    /// The voltage at full command [V].
    pub voltage_max: f64,
    /// The command that sets `voltage_max` [Pa].
    pub full_yield_stress: f64,
}

impl VoltageRange {
    /// Check the range: finite, non-negative voltages with `voltage_max >= voltage_min`, and
    /// a positive full command.
    pub fn checked(self) -> Result<Self, ParamError> {
        check_non_negative("voltage_min", self.voltage_min)?;
        check_non_negative("voltage_max", self.voltage_max)?;
        check_finite("voltage_max", self.voltage_max)?;
        if self.voltage_max < self.voltage_min {
            return Err(ParamError::BelowMinimum {
                name: "voltage_max",
                value: self.voltage_max,
                min: self.voltage_min,
            });
        }
        touchdown_core::check_positive("full_yield_stress", self.full_yield_stress)?;
        check_finite("full_yield_stress", self.full_yield_stress)?;
        Ok(self)
    }

    /// The voltage [V] a command `yield_stress` [Pa] sets (a negative or non-finite command
    /// counts as none).
    #[inline]
    pub fn voltage(&self, yield_stress: f64) -> f64 {
        let fraction = if yield_stress > 0.0 && yield_stress.is_finite() {
            (yield_stress / self.full_yield_stress).min(1.0)
        } else {
            0.0
        };
        self.voltage_min + (self.voltage_max - self.voltage_min) * fraction
    }
}

/// A hysteretic damper as a strut's [`Damper`]: displacement `x = s`, velocity `ẋ = ṡ`
/// (compression positive), its force resisting compression, its states `[z, y, u]` carried by
/// the integrator. The valve's stateless laws read the damper at rest (`z = 0`, `y = s`,
/// `u` the commanded voltage); it has no breakaway band.
///
/// For `n = 2` the hysteresis has two branches in the distance `p` it is driven over
/// (`ṗ = w`): loading (`w z > 0`), `dz/dp = A - (β + γ) z²`, which saturates at
/// `r = sqrt(A / (β + γ))`, and unloading, `dz/dp = A - (β - γ) z²`. Integrated as `z`,
/// the loading branch is stiff near `r` (the rate `2 sqrt(A (β + γ)) |w|`, some 10^5 /s at
/// 1 m/s for a laboratory damper), which holds an explicit integrator's steps to microseconds
/// for the whole stroke. Loading is therefore carried as `φ` with `z = d r tanh φ`
/// (`d = sign w`), whose rate `φ̇ = sqrt(A (β + γ)) |w|` is exact and not stiff; unloading as
/// `z` itself. The branch is a segment ([`Damper::state_margin`]): its switches (a reversal
/// `w = 0` while loading, `w z = 0` while unloading) are located, and each representation
/// is exact, so the switch from unloading may come at any point of loading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutDamper<H> {
    model: H,
    range: VoltageRange,
    /// The loading branch's `(r, k)`, from the model once ([`StrutDamper::new`]).
    loading: Option<(f64, f64)>,
}

/// The segment whose state is `z` itself: unloading, and every state of a law without the
/// loading branch's closed form.
const DIRECT: usize = 0;
/// Loading in compression (`d = +1`): the state is `φ`.
const LOADING_UP: usize = 1;
/// Loading in extension (`d = -1`).
const LOADING_DOWN: usize = 2;

impl<H: Hysteretic> StrutDamper<H> {
    /// `model` in a strut, its voltage set by the command over `range`.
    pub fn new(model: H, range: VoltageRange) -> Self {
        let [gamma, beta, a, n] = model.hysteresis();
        let c = beta + gamma;
        let loading = (n.to_bits() == 2.0_f64.to_bits() && c > 0.0 && a > 0.0)
            .then(|| ((a / c).sqrt(), (a * c).sqrt()));
        Self {
            model,
            range,
            loading,
        }
    }

    /// The model.
    pub fn model(&self) -> &H {
        &self.model
    }

    /// How the command sets its voltage.
    pub fn range(&self) -> &VoltageRange {
        &self.range
    }

    fn at_rest(&self, stroke: f64, yield_stress: f64) -> States {
        self.model.at_rest(stroke, self.range.voltage(yield_stress))
    }

    /// `(r, k)` = `(sqrt(A / (β + γ)), sqrt(A (β + γ)))` of a hysteresis with the closed-form
    /// loading branch (`n = 2`, `β + γ > 0`, `A > 0`).
    #[inline]
    fn loading_branch(&self) -> Option<(f64, f64)> {
        self.loading
    }

    /// The direction `d` of a loading segment.
    #[inline]
    fn direction(segment: usize) -> f64 {
        if segment == LOADING_DOWN { -1.0 } else { 1.0 }
    }

    /// The inner displacement's rate `ẏ` and the states' rates in `segment`'s representation,
    /// at the physical states `s`: the inner motion once, as it drives both the hysteresis
    /// and `y`.
    #[inline]
    fn rates_of(
        &self,
        segment: usize,
        s: &States,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> (f64, States) {
        let (w, yd) = self.model.drive(s, stroke, rate);
        let zd = match (segment, self.loading_branch()) {
            (LOADING_UP | LOADING_DOWN, Some((_, k))) => k * Self::direction(segment) * w,
            _ => {
                let [gamma, beta, a, n] = self.model.hysteresis();
                hysteresis_rate(s[Z], w, gamma, beta, a, n)
            }
        };
        let v = self.range.voltage(yield_stress);
        (yd, [zd, yd, self.model.filter_rate(s[U], v)])
    }

    /// The physical states `[z, y, u]` of `s` held in `segment`'s representation.
    #[inline]
    fn physical(&self, segment: usize, s: &States) -> States {
        match (segment, self.loading_branch()) {
            (LOADING_UP | LOADING_DOWN, Some((r, _))) => [
                Self::direction(segment) * r * saturating_tanh(s[Z]),
                s[Y],
                s[U],
            ],
            _ => *s,
        }
    }
}

/// `tanh φ` by one exponential: `±1` where it is so to the last bit (`|φ| >= 22`, the
/// library's own bound); below, `(1 - e) / (1 + e)` with `e = exp(-2|φ|)` where `e <= 1/3`
/// leaves no cancellation (`|φ| >= 0.55`), else `-m / (2 + m)` with `m = expm1(-2|φ|)`. Both
/// are within 3 ulp of the library's, whose call costs an `expm1` and as much again.
#[inline]
fn saturating_tanh(phi: f64) -> f64 {
    let a = phi.abs();
    let t = if a >= 22.0 { 1.0 } else { unsaturated_tanh(a) };
    t.copysign(phi)
}

/// `tanh a` for `0 <= a < 22` (NaN for NaN), out of line: inlined, it keeps the states' rates
/// from inlining into the evaluation.
#[inline(never)]
fn unsaturated_tanh(a: f64) -> f64 {
    if a >= 0.55 {
        let e = (-2.0 * a).exp();
        (1.0 - e) / (1.0 + e)
    } else {
        let m = (-2.0 * a).exp_m1();
        -m / (2.0 + m)
    }
}

impl<H: Hysteretic> Damper for StrutDamper<H> {
    fn force(&self, rate: f64, yield_stress: f64) -> f64 {
        self.force_at(0.0, rate, yield_stress)
    }

    fn breakaway_force(&self, _yield_stress: f64) -> f64 {
        0.0
    }

    fn force_at(&self, stroke: f64, rate: f64, yield_stress: f64) -> f64 {
        let s = self.at_rest(stroke, yield_stress);
        self.model.force(&s, stroke, rate)
    }

    fn has_kinks(&self) -> bool {
        self.loading_branch().is_some()
    }

    #[inline]
    fn has_states(&self) -> bool {
        true
    }

    fn initial_states(&self, stroke: f64, yield_stress: f64) -> DamperStates {
        self.at_rest(stroke, yield_stress)
    }

    #[inline]
    fn force_with_states(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        _yield_stress: f64,
    ) -> f64 {
        self.model
            .force(&self.physical(segment, states), stroke, rate)
    }

    #[inline]
    fn state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> DamperStates {
        let s = self.physical(segment, states);
        self.rates_of(segment, &s, stroke, rate, yield_stress).1
    }

    #[inline]
    fn force_and_state_rates(
        &self,
        states: &DamperStates,
        segment: usize,
        stroke: f64,
        rate: f64,
        yield_stress: f64,
    ) -> (f64, DamperStates) {
        let s = self.physical(segment, states);
        let (yd, rates) = self.rates_of(segment, &s, stroke, rate, yield_stress);
        (self.model.force_driven(&s, stroke, rate, yd), rates)
    }

    /// The model's [`Hysteretic::force_rate`] at the physical states: the loading branch's
    /// `ż = d r (1 - tanh² φ) φ̇`.
    fn force_rate_with_states(
        &self,
        states: &DamperStates,
        state_rates: &DamperStates,
        segment: usize,
        (stroke, rate, acceleration): (f64, f64, f64),
    ) -> Option<f64> {
        let (s, sd) = match (segment, self.loading_branch()) {
            (LOADING_UP | LOADING_DOWN, Some((r, _))) => {
                let (d, t) = (Self::direction(segment), saturating_tanh(states[Z]));
                let mut sd = *state_rates;
                sd[Z] = d * r * (1.0 - t * t) * state_rates[Z];
                ([d * r * t, states[Y], states[U]], sd)
            }
            _ => (*states, *state_rates),
        };
        self.model.force_rate(&s, &sd, stroke, rate, acceleration)
    }

    fn state_margin(&self, segment: usize, states: &DamperStates, stroke: f64, rate: f64) -> f64 {
        let Some((r, _)) = self.loading_branch() else {
            return f64::INFINITY;
        };
        let s = self.physical(segment, states);
        let w = self.model.hysteresis_velocity(&s, stroke, rate);
        match segment {
            LOADING_UP | LOADING_DOWN => Self::direction(segment) * w,
            // Unloading while `w` and `z` have opposite signs (scaled to a velocity).
            _ => -w * s[Z] / r,
        }
    }

    /// `z` against its bound, `φ` with `z`'s tolerance over `r` (`z`'s slope in it at
    /// `φ = 0`, its largest) and its range `z`'s over `r`, 1; `y` as a displacement; `u`
    /// against the top of the range.
    fn state_error_scales(&self, segment: usize) -> [(f64, f64); 3] {
        let bound = self.model.z_bound();
        let z_range = if bound.is_finite() { bound } else { 0.0 };
        let voltage = (1.0, self.range.voltage_max);
        match (segment, self.loading_branch()) {
            (LOADING_UP | LOADING_DOWN, Some((r, _))) => [(1.0 / r, 1.0), (1.0, 0.0), voltage],
            _ => [(1.0, z_range), (1.0, 0.0), voltage],
        }
    }

    fn enter_state_segment(
        &self,
        segment: usize,
        states: &mut DamperStates,
        stroke: f64,
        rate: f64,
        crossed: bool,
    ) -> usize {
        let Some((r, _)) = self.loading_branch() else {
            return DIRECT;
        };
        if !crossed && self.state_margin(segment, states, stroke, rate) >= 0.0 {
            return segment;
        }
        let s = self.physical(segment, states);
        if segment != DIRECT {
            // A reversal: unloading from here.
            *states = s;
            return DIRECT;
        }
        // Loading from here: in the direction of `z`, or at a zero of `z` of `w`.
        let (z, w) = (s[Z], self.model.hysteresis_velocity(&s, stroke, rate));
        let d = if z.abs() > 1e-6 * r {
            z.signum()
        } else {
            w.signum()
        };
        if d == 0.0 || d.is_nan() {
            return DIRECT;
        }
        // |z| < r on every branch; the bound keeps atanh finite at rounding.
        states[Z] = (d * z / r).clamp(-1.0, 1.0 - f64::EPSILON).atanh();
        if d > 0.0 { LOADING_UP } else { LOADING_DOWN }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BoucWen, SPENCER_1997, Spencer, SpencerParams};
    use proptest::prelude::*;

    const RANGE: VoltageRange = VoltageRange {
        voltage_min: 0.0,
        voltage_max: 2.25,
        full_yield_stress: 5.0e4,
    };

    /// Spencer's preset with its forces scaled by `scale` and its hysteresis by `shape`.
    fn spencer(scale: f64, shape: f64) -> StrutDamper<Spencer> {
        let p = SPENCER_1997;
        let model = Spencer::new(SpencerParams {
            c0a: p.c0a * scale,
            c0b: p.c0b * scale,
            k0: p.k0 * scale,
            c1a: p.c1a * scale,
            c1b: p.c1b * scale,
            alpha_a: p.alpha_a * scale,
            alpha_b: p.alpha_b * scale,
            gamma: p.gamma * shape,
            beta: p.beta / shape,
            ..p
        })
        .unwrap();
        StrutDamper::new(model, RANGE)
    }

    fn bouc_wen() -> StrutDamper<BoucWen> {
        StrutDamper::new(crate::tests::bouc_wen(), RANGE)
    }

    /// `ż` from the loading representation's `φ̇`: `d r sech²φ φ̇`.
    fn z_rate<H: Hysteretic>(d: &StrutDamper<H>, seg: usize, s: &States, rates: &States) -> f64 {
        match (seg, d.loading_branch()) {
            (LOADING_UP | LOADING_DOWN, Some((r, _))) => {
                let sech = 1.0 / s[Z].cosh();
                StrutDamper::<H>::direction(seg) * r * sech * sech * rates[Z]
            }
            _ => rates[Z],
        }
    }

    /// Every representation means the same damper: entering the loading branch from the
    /// direct one keeps `z`, the force and `ż` (within 1e-9); its margin is then positive;
    /// a reversal back keeps them too. States with `|z|` up to 0.999 of the bound, strokes
    /// ±0.3 m, rates ±5 m/s, 0-2.25 V; forces 1-100 times the preset's, γ/β 0.3-3.
    fn representations_agree<H: Hysteretic>(
        d: &StrutDamper<H>,
        z_fraction: f64,
        x: f64,
        xd: f64,
        tau: f64,
    ) -> Result<(), TestCaseError> {
        let (r, _) = d.loading_branch().unwrap();
        let v = d.range.voltage(tau);
        let direct: States = [z_fraction * r, x + 1e-3 * z_fraction, v];
        let w = d.model.hysteresis_velocity(&direct, x, xd);
        prop_assume!((w * direct[Z]).abs() > 1e-9 * r);
        let mut moved = direct;
        let seg = d.enter_state_segment(DIRECT, &mut moved, x, xd, false);
        if w * direct[Z] < 0.0 {
            // Unloading: the direct representation holds.
            prop_assert_eq!(seg, DIRECT);
            prop_assert!(d.state_margin(DIRECT, &direct, x, xd) > 0.0);
            return Ok(());
        }
        prop_assert!(seg == LOADING_UP || seg == LOADING_DOWN);
        prop_assert!(d.state_margin(seg, &moved, x, xd) > 0.0);
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale;
        let physical = d.physical(seg, &moved);
        prop_assert!(
            close(physical[Z], direct[Z], r),
            "{:?} {:?}",
            physical,
            direct
        );
        let (f0, f1) = (
            d.force_with_states(&direct, DIRECT, x, xd, tau),
            d.force_with_states(&moved, seg, x, xd, tau),
        );
        prop_assert!(close(f0, f1, f0.abs().max(1.0)), "{} {}", f0, f1);
        let (r0, r1) = (
            d.state_rates(&direct, DIRECT, x, xd, tau),
            d.state_rates(&moved, seg, x, xd, tau),
        );
        let zd = z_rate(d, seg, &moved, &r1);
        prop_assert!(close(zd, r0[Z], r0[Z].abs().max(1e-6)), "{} {}", zd, r0[Z]);
        prop_assert!(close(r1[Y], r0[Y], r0[Y].abs().max(1e-9)));
        prop_assert!(close(r1[U], r0[U], r0[U].abs().max(1e-9)));
        // A located reversal returns to the direct representation with the same states.
        let mut back = moved;
        prop_assert_eq!(d.enter_state_segment(seg, &mut back, x, xd, true), DIRECT);
        prop_assert!(close(back[Z], direct[Z], r));
        Ok(())
    }

    /// The force's rate in closed form against its central difference along the flow of the
    /// states (in the representation they are held in), the stroke, its rate and an
    /// acceleration `xdd`.
    fn the_force_rate_is_the_forces_derivative<H: Hysteretic>(
        d: &StrutDamper<H>,
        (z_fraction, x, xd, xdd, tau): (f64, f64, f64, f64, f64),
    ) -> Result<(), TestCaseError> {
        let r = d.model.z_bound();
        let v = RANGE.voltage(tau);
        let mut states: States = [z_fraction * r, x + 1e-3 * z_fraction, 0.5 * v];
        let seg = d.enter_state_segment(DIRECT, &mut states, x, xd, false);
        let rates = d.state_rates(&states, seg, x, xd, tau);
        let exact = d.force_rate_with_states(&states, &rates, seg, (x, xd, xdd));
        let exact = exact.ok_or_else(|| TestCaseError::fail("no closed form"))?;
        let delta = 1e-9;
        let at = |k: f64| {
            let s: States = std::array::from_fn(|i| states[i] + k * delta * rates[i]);
            d.force_with_states(&s, seg, x + k * delta * xd, xd + k * delta * xdd, tau)
        };
        let difference = (at(1.0) - at(-1.0)) / (2.0 * delta);
        let scale = exact.abs() + 1e-9 * at(0.0).abs() / delta;
        prop_assert!(
            (exact - difference).abs() <= 1e-5 * scale,
            "segment {} exact {} difference {}",
            seg,
            exact,
            difference
        );
        Ok(())
    }

    proptest! {
        #[test]
        fn spencer_representations_agree(
            scale in 1.0..100.0_f64, shape in 0.3..3.0_f64, zf in -0.999..0.999_f64,
            x in -0.3..0.3_f64, xd in -5.0..5.0_f64, tau in 0.0..6e4_f64,
        ) {
            representations_agree(&spencer(scale, shape), zf, x, xd, tau)?;
        }

        #[test]
        fn spencer_force_rates_are_exact(
            scale in 1.0..100.0_f64, shape in 0.3..3.0_f64, zf in -0.999..0.999_f64,
            x in -0.3..0.3_f64, xd in -5.0..5.0_f64, xdd in -300.0..300.0_f64,
            tau in 0.0..6e4_f64,
        ) {
            the_force_rate_is_the_forces_derivative(&spencer(scale, shape), (zf, x, xd, xdd, tau))?;
        }

        #[test]
        fn bouc_wen_force_rates_are_exact(
            zf in -0.999..0.999_f64, x in -0.3..0.3_f64, xd in -5.0..5.0_f64,
            xdd in -300.0..300.0_f64, tau in 0.0..6e4_f64,
        ) {
            the_force_rate_is_the_forces_derivative(&bouc_wen(), (zf, x, xd, xdd, tau))?;
        }

        #[test]
        fn bouc_wen_representations_agree(
            zf in -0.999..0.999_f64, x in -0.3..0.3_f64, xd in -5.0..5.0_f64, tau in 0.0..6e4_f64,
        ) {
            representations_agree(&bouc_wen(), zf, x, xd, tau)?;
        }

        /// The command's voltage rises with it from `voltage_min` and holds at `voltage_max`
        /// from `full_yield_stress`; a bad command is none.
        #[test]
        fn the_voltage_follows_the_command(a in 0.0..1e5_f64, b in 0.0..1e5_f64) {
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            prop_assert!(RANGE.voltage(lo) <= RANGE.voltage(hi));
            prop_assert!((0.0..=2.25).contains(&RANGE.voltage(hi)));
            prop_assert!((RANGE.voltage(5.0e4 + lo) - 2.25).abs() < 1e-15);
            prop_assert!(RANGE.voltage(-lo).abs() < f64::MIN_POSITIVE);
            prop_assert!(RANGE.voltage(f64::NAN).abs() < f64::MIN_POSITIVE);
        }
    }

    /// The shortcut is the library's `tanh` to the bit where it saturates, within 3 ulp
    /// across the exponential's range and its two bounds, odd, and never beyond `±1`.
    #[test]
    fn the_shortcut_tanh_is_the_librarys() {
        for i in 0..20_000 {
            let phi = f64::from(i) * 2.3e-3 + 22.0;
            for x in [phi, -phi, 1e3 * phi, f64::INFINITY] {
                assert_eq!(saturating_tanh(x).to_bits(), x.tanh().to_bits(), "{x}");
            }
        }
        for i in 0..200_000 {
            let phi = f64::from(i) * 1.1e-4;
            for x in [phi, -phi] {
                let (t, exact) = (saturating_tanh(x), x.tanh());
                assert!((t - exact).abs() <= 3.0 * f64::EPSILON * exact.abs(), "{x}");
                assert!(t.abs() <= 1.0 && t.to_bits() == (-saturating_tanh(-x)).to_bits());
            }
        }
        assert!(saturating_tanh(f64::NAN).is_nan());
    }

    /// Each state's error scale: `z` against its bound, `φ` in `z`'s units with its range
    /// one (`z`'s over `r`), `y` alone, `u` against the range's top; a hysteresis without a
    /// bound (`β + γ = 0`) measures `z` against `atol` alone.
    #[test]
    fn the_states_errors_are_measured_against_their_ranges() {
        let d = spencer(1.0, 1.0);
        let r = d.model().z_bound();
        let p = SPENCER_1997;
        assert!((r - (p.a / (p.beta + p.gamma)).sqrt()).abs() < 1e-15);
        let (up, direct) = (
            d.state_error_scales(LOADING_UP),
            d.state_error_scales(DIRECT),
        );
        assert_eq!(up, [(1.0 / r, 1.0), (1.0, 0.0), (1.0, 2.25)]);
        assert_eq!(d.state_error_scales(LOADING_DOWN), up);
        assert_eq!(direct, [(1.0, r), (1.0, 0.0), (1.0, 2.25)]);
        // n = 1.5 stays direct; a hysteresis of no bound.
        let model = BoucWen {
            n: 1.5,
            ..crate::tests::bouc_wen()
        };
        let z_bound = model.z_bound();
        assert!(z_bound.is_finite() && z_bound > 0.0);
        let bound = StrutDamper::new(model, RANGE).state_error_scales(DIRECT);
        assert_eq!(bound[0], (1.0, z_bound));
        let unbounded = BoucWen {
            beta: 0.0,
            gamma: 0.0,
            ..crate::tests::bouc_wen()
        };
        assert!(unbounded.z_bound().is_infinite());
        let scales = StrutDamper::new(unbounded, RANGE).state_error_scales(DIRECT);
        assert_eq!(scales[0], (1.0, 0.0));
    }

    /// A law without the closed-form branch (`n != 2`) stays in the direct representation.
    #[test]
    fn other_exponents_integrate_z_itself() {
        let model = BoucWen {
            n: 1.5,
            ..crate::tests::bouc_wen()
        };
        let d = StrutDamper::new(model, RANGE);
        assert!(d.loading_branch().is_none() && !d.has_kinks());
        let mut s = [1e-3, 0.0, 1.0];
        assert_eq!(
            d.enter_state_segment(DIRECT, &mut s, 0.0, 1.0, true),
            DIRECT
        );
        assert!(d.state_margin(DIRECT, &s, 0.0, 1.0).is_infinite());
    }
}
