//! The driver's start: its state at first contact, from the gear and the settings.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::*;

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
    pub(super) fn new(gear: &'a Gear<G, D, T, L, C, F>, settings: &'a Settings) -> Self {
        let a = gear.aircraft();
        let energy_scale = a
            .touchdown_energy()
            .max(a.total_weight() * gear.stroke_limit());
        let mut atol = Full::<N>::repeat(settings.atol);
        for i in VALVE_WORK..=LIFT_WORK {
            atol[i] = settings.atol * energy_scale;
        }
        atol[STOP_WORK] = f64::INFINITY;
        let y0 = gear.initial_state();
        let mut y = Full::<N>::zeros();
        y.fixed_rows_mut::<4>(0).copy_from(&y0);
        if N >= WITH_STATES {
            // The coil of a law that commands a constant is on before contact; any other
            // starts from off, as a sampled law's first hold does.
            let tau = gear.constant_yield_stress().unwrap_or(0.0);
            let states = gear.damper().initial_states(0.0, tau);
            for (i, s) in states.into_iter().enumerate() {
                y[DAMPER_STATES + i] = s;
            }
        }
        let mut breakpoints: Vec<f64> = (gear.lift().breakpoints().iter())
            .chain(gear.control().breakpoints())
            .copied()
            .filter(|&b| b > 0.0 && b < settings.duration)
            .collect();
        breakpoints.sort_by(|a, b| b.total_cmp(a));
        let period = gear
            .control()
            .sample_period()
            .filter(|p| p.is_finite() && *p > 0.0);
        let mut driver = Self {
            gear,
            settings,
            // The wheel's velocity is measured against the larger of the two speeds: passing
            // through zero in its hop, it would otherwise hold the steps to a fraction of what
            // the motion needs. The displacements keep their own scales: the tyre's deflection
            // is a tenth of the sprung mass's travel, and the tyre's work hangs on it.
            tolerance: rk::Tolerance::componentwise(settings.rtol, atol).shared(V_U, V_L),
            force_tol: 1e-10 * (a.total_weight() + gear.gas().force(0.0)),
            t: 0.0,
            y,
            mode: Mode::LockedTop,
            on_ground: true,
            impact_loss: 0.0,
            stick_loss: 0.0,
            // One allocation for the whole history: regrowing it costs copies and, for a
            // history this size, page mappings that serialise parallel runs.
            samples: Vec::with_capacity(
                (settings.duration / settings.output_interval) as usize + 64,
            ),
            events: Vec::new(),
            next_output: 0,
            tracker: Tracker {
                upper_velocity_min: f64::INFINITY,
                max_stroke: max_stroke::MaxStroke::new(
                    gear.stroke_limit(),
                    settings.rtol,
                    settings.atol,
                ),
                ..Tracker::default()
            },
            steps: 0,
            rejected: 0,
            stops: 0,
            impacts: Vec::new(),
            events_recorded: 0,
            evaluations: 0,
            burst: (0.0, 0),
            breakpoints,
            period,
            fixed_yield_stress: period
                .is_none()
                .then(|| gear.constant_yield_stress())
                .flatten(),
            rate_cache: None,
            end_rate_cache: None,
            hold: None,
            next_sample: 1,
            tyre_segment: gear.tyre().deflection_segment(0.0, y0[V_L]),
            valve_segment: gear.damper().stroke_segment(0.0, 0.0),
            kinks: gear.tyre().has_kinks() || gear.damper().has_kinks(),
            friction_work: 0.0,
            friction_phase: None,
            in_stop: None,
            stick_margin: 0.0,
            rate_zero: None,
            phase_rate_max: 0.0,
            phase_steps: 0,
            creeping: false,
            branch: None,
            force_watch: branch::ForceWatch::default(),
            near_dip: std::cell::Cell::new(None),
            kink_rate: std::cell::Cell::new(None),
            approach: approach::Approach::default(),
            pending_graze: None,
            stiff: false,
            switch_votes: 0,
            fore_aft: gear.spin_up().map(|model| {
                fore_aft::ForeAft::new(
                    *model,
                    settings.rtol,
                    settings.atol,
                    a.total_weight(),
                    energy_scale,
                    settings.max_events,
                )
            }),
        };
        driver.measure_states_in(driver.valve_segment);
        driver
    }
}
