//! One trial step of the phase under way, by its kernel: Tsitouras 5(4), or ARK5(4)8L[2]SA where
//! a damper's internal states are stiff (a held strut; a stroke that finds them so).

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::*;

/// `h ρ` beyond which a Tsitouras step is held by its stability (its bound on the negative
/// real axis is 3.51) rather than its accuracy.
const STIFF_SPAN: f64 = 2.5;

/// `h ρ` below which an additive step would pass as a Tsitouras one with room to spare.
const NON_STIFF_SPAN: f64 = 1.0;

/// Accepted steps in a row that switch to the additive kernel, and back: DOPRI5's counts
/// (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10). A reversal's brief relaxation, over
/// which the accuracy asks steps as short as the stability, switches nothing.
const STIFF_AFTER: u32 = 15;
const NON_STIFF_AFTER: u32 = 6;

impl<
    'a,
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
    const N: usize,
    const M: usize,
> Driver<'a, G, D, T, L, C, F, N, M>
{
    /// Whether the step takes the additive kernel: a gear whose damper has states, where they
    /// are stiff ([`Driver::watch_stiffness`]). Held, the damper's hysteresis relaxes to rest at
    /// its pre-yield rate, which would hold an explicit step to a few times its inverse for as
    /// long as the strut is held (the motion about it is a rigid body's); stroking, the
    /// accuracy mostly sets the steps and a Tsitouras step costs less, but where the hysteresis
    /// saturates stiffly (`n != 2`, carried as `z` itself) or relaxes at length, the states'
    /// stiffness does.
    pub(super) fn additive(&self) -> bool {
        N >= WITH_STATES && self.stiff
    }

    /// The kernel a phase starts on: the additive one for a held strut.
    pub(super) fn start_kernel(&mut self) {
        (self.stiff, self.switch_votes) = (N >= WITH_STATES && self.mode.is_locked(), 0);
    }

    /// After accepting `step`, whose kernel estimated the states' stiffness: switch to the
    /// additive kernel after [`STIFF_AFTER`] steps in a row held near Tsitouras's stability
    /// bound (`h ρ` above [`STIFF_SPAN`]), back after [`NON_STIFF_AFTER`] well inside it
    /// (below [`NON_STIFF_SPAN`]). The gap between the two keeps the kernel from flapping.
    /// Tsitouras's estimate from its stages reads the whole coupled Jacobian, whose scaled
    /// coupling of the states to the motion is far from normal and can put it orders above
    /// the radius; so the last of a run of stiff steps is confirmed by the states' own
    /// Jacobian ([`rk::imex::states_stiffness`], as the additive kernel's Newton Jacobian
    /// reads it), and an unconfirmed run starts again. A held strut stays on the additive
    /// kernel: its states relax, and a Tsitouras step there would cost as much.
    pub(super) fn watch_stiffness(&mut self, step: &rk::Step<N>) {
        if N < WITH_STATES || self.mode.is_locked() || !step.stiffness.is_finite() {
            return;
        }
        let span = step.h * step.stiffness;
        if self.stiff {
            self.switch_votes = if span < NON_STIFF_SPAN {
                self.switch_votes + 1
            } else {
                0
            };
            if self.switch_votes >= NON_STIFF_AFTER {
                (self.stiff, self.switch_votes) = (false, 0);
            }
            return;
        }
        self.switch_votes = if span > STIFF_SPAN {
            self.switch_votes + 1
        } else {
            0
        };
        if self.switch_votes >= STIFF_AFTER {
            self.stiff = step.h * self.states_stiffness(step) > STIFF_SPAN;
            self.switch_votes = 0;
        }
    }

    /// The spectral radius of the damper's states' Jacobian at the end of `step` [1/s].
    fn states_stiffness(&self, step: &rk::Step<N>) -> f64 {
        let x: SVector<f64, M> = rk::head(&step.y1);
        let w: [f64; 3] = std::array::from_fn(|q| {
            self.tolerance
                .scale(DAMPER_STATES + q, x[DAMPER_STATES + q])
        });
        let mut g = |t: f64, x: &SVector<f64, M>| self.state_rates_at(t, x);
        rk::imex::states_stiffness(&mut g, step.t1(), &x, DAMPER_STATES, &w)
    }

    /// One trial step in the current mode, with the evaluation at its end written to `end`
    /// (the last stage is evaluated there, so its forces come for free). The step is returned
    /// as the integrator builds it, not moved: it is the loop's largest value.
    /// `gas0` is the gas force at `y0` (the start's evaluation has it): the inner stages take
    /// theirs from its expansion, the last from the law, so that no step's start inherits
    /// another's rounding.
    pub(super) fn step(
        &mut self,
        t0: f64,
        y0: &Full<N>,
        (f0, gas0): (&Full<N>, f64),
        h: f64,
        end: &mut Evaluation,
    ) -> rk::Step<N> {
        let mode = self.mode;
        let additive = self.additive();
        self.evaluations += if additive {
            rk::imex::EVALUATIONS
        } else {
            rk::EVALUATIONS
        };
        let base = Some((y0.stroke(), gas0));
        let this = &*self;
        let mut f = |t: f64, x: &SVector<f64, M>, at_end: bool| {
            let (d, e) = this.rhs(mode, t, x, if at_end { None } else { base });
            if at_end {
                *end = e;
            }
            d
        };
        if additive {
            let mut g = |t: f64, x: &SVector<f64, M>| this.state_rates_at(t, x);
            return rk::imex::step::<N, M, DAMPER_STATES>(
                &mut f,
                &mut g,
                t0,
                y0,
                f0,
                h,
                &self.tolerance,
                !mode.is_locked(),
            );
        }
        if N >= WITH_STATES {
            return rk::step_estimating_stiffness(&mut f, t0, y0, f0, h, &self.tolerance);
        }
        rk::step_marking_end(&mut f, t0, y0, f0, h, &self.tolerance)
    }
}
