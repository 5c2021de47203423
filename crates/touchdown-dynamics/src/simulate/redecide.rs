//! Re-decision: a landing whose first solve takes a branch within its resolution is solved
//! again at tighter tolerances, down to the floor (docs/model.md, "Re-decision").

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::{Driver, HEAD, WIDTH, WITH_STATES};
use crate::Simulation;
use crate::gear::Gear;
use crate::settings::{Settings, SolveError};

/// The steps a re-decision's solve may take, as a multiple of the first solve's.
const REDECIDE_BUDGET: usize = 8;

/// The least such budget, for a landing of few steps.
const REDECIDE_MIN_BUDGET: usize = 10_000;

/// The landing at valid `settings`, re-decided: the first solve that flags nothing, or the
/// floor's; a first solve that fails is returned with its error.
pub(super) fn solved<G, D, T, L, C, F>(
    gear: &Gear<G, D, T, L, C, F>,
    settings: &Settings,
) -> (Simulation, Option<SolveError>)
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    let (mut run, error) = solve(gear, settings);
    if error.is_some() {
        return (run, error);
    }
    let mut tried = *settings;
    let mut work = (run.steps, run.rejected_steps, run.evaluations);
    // A tighter solve costs about (rtol ratio)^(1/5) more steps; one that needs far more (a
    // strut creeping at its rate's resolution, which shrinks with the tolerance) stops at this
    // budget and the last solve stands.
    let budget = (REDECIDE_BUDGET * (run.steps + run.rejected_steps))
        .max(REDECIDE_MIN_BUDGET)
        .min(settings.max_steps);
    while !run.metrics.branch_sensitive.is_empty()
        && let Some(tighter) = tried.tightened()
    {
        let bounded = Settings {
            max_steps: budget,
            ..tighter
        };
        let (next, error) = solve(gear, &bounded);
        work = (
            work.0 + next.steps,
            work.1 + next.rejected_steps,
            work.2 + next.evaluations,
        );
        if error.is_some() {
            // The tighter solve could not finish within the bounds: the last one stands.
            break;
        }
        run = next;
        run.redecided_rtol = Some(tighter.rtol);
        tried = tighter;
    }
    (run.steps, run.rejected_steps, run.evaluations) = work;
    (run, None)
}

/// One solve of the landing at `settings`, kept up to its failure.
fn solve<G, D, T, L, C, F>(
    gear: &Gear<G, D, T, L, C, F>,
    settings: &Settings,
) -> (Simulation, Option<SolveError>)
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    if gear.damper().has_states() {
        run::<_, _, _, _, _, _, WITH_STATES, WITH_STATES>(gear, settings)
    } else {
        run::<_, _, _, _, _, _, WIDTH, HEAD>(gear, settings)
    }
}

/// [`solve`] with the integrated vector `N` wide, its stages reading the first `M`.
fn run<G, D, T, L, C, F, const N: usize, const M: usize>(
    gear: &Gear<G, D, T, L, C, F>,
    settings: &Settings,
) -> (Simulation, Option<SolveError>)
where
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
{
    let mut driver = Driver::<G, D, T, L, C, F, N, M>::new(gear, settings);
    let error = driver.integrate().err();
    (driver.finish(), error)
}
