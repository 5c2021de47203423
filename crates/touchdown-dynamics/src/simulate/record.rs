//! Recording: the sampled history and its event rows, and the energy account.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::{
    Driver, Full, LIFT_WORK, Point, STOP_WORK, Strut, TYRE_WORK, V_L, V_U, VALVE_WORK, X_L, X_U,
};
use crate::gear::Evaluation;
use crate::gear::Mode;
use crate::rk;
use crate::settings::SolveError;
use crate::spin_up::Drag;
use crate::{EnergyAccount, Event, Row, Sample};
use touchdown_core::Hold;

/// The discrete state a history row shows beside the motion: the strut's mode, the tyre on
/// the ground or not, and a sampled controller's hold.
#[derive(Debug, Clone, Copy)]
pub(super) struct Discrete {
    pub(super) mode: Mode,
    pub(super) on_ground: bool,
    pub(super) hold: Option<Hold>,
}

/// The history row of `(t, y)` with evaluation `ev` in the discrete state `d`, with the
/// fore-aft state `drag` of a gear with spin-up.
pub(super) fn row<const N: usize>(
    t: f64,
    y: &Full<N>,
    ev: &Evaluation,
    d: Discrete,
    drag: Option<Drag>,
    row: Row,
) -> Sample {
    let Discrete {
        mode,
        on_ground,
        hold,
    } = d;
    Sample {
        time: t,
        upper_displacement: y[X_U],
        upper_velocity: y[V_U],
        lower_displacement: y[X_L],
        lower_velocity: y[V_L],
        upper_acceleration: ev.derivative[V_U],
        lower_acceleration: ev.derivative[V_L],
        stroke: y.stroke(),
        stroke_rate: y.stroke_rate(),
        gas_force: ev.forces.gas,
        hydraulic_force: ev.forces.hydraulic,
        strut_force: ev.forces.strut,
        tyre_force: ev.forces.tyre,
        lift_force: ev.forces.lift,
        yield_stress: ev.yield_stress,
        commanded_yield_stress: hold.map_or(ev.yield_stress, |h| h.command),
        mode,
        on_ground,
        drag,
        row,
    }
}

impl<
    G: GasSpring,
    D: Damper,
    T: Tyre,
    L: Lift,
    C: Control,
    F: Friction,
    const N: usize,
    const M: usize,
> Driver<'_, G, D, T, L, C, F, N, M>
{
    /// Bookkeeping for an accepted step that ends without a switch: extrema inside it, the
    /// sampled history, and the step's end point.
    pub(super) fn finish_step(
        &mut self,
        step: &rk::Step<N>,
        f0: &Full<N>,
        ev0: &Evaluation,
        ev1: &Evaluation,
    ) -> Result<(), SolveError> {
        // The wheel first: every row of the piece shows its state.
        let grip_events = if self.fore_aft.is_some() {
            self.advance_wheel(step)?
        } else {
            Vec::new()
        };
        let mut grip_events = grip_events.iter().peekable();
        self.observe_extrema(step, f0, ev0, ev1);
        let dt = self.settings.output_interval;
        loop {
            let t_out = self.next_output as f64 * dt;
            while let Some(e) = grip_events.next_if(|e| e.time <= t_out) {
                self.record_grip_event(step, e)?;
            }
            if t_out > step.t1() || t_out > self.settings.duration * (1.0 + 1e-12) {
                break;
            }
            // A sample at the instant of the row before it (the start, an event) would repeat it.
            let repeated = self
                .samples
                .last()
                .is_some_and(|last| last.time.to_bits() == t_out.to_bits());
            if t_out >= step.t0 && !repeated {
                let y = step.at(t_out);
                let ev = self.evaluate(self.mode, t_out, &y);
                self.record(t_out, &y, &ev, Point::Sample);
            }
            self.next_output += 1;
        }
        for e in grip_events {
            self.record_grip_event(step, e)?;
        }
        self.t = step.t1();
        self.y = step.y1;
        self.check_energy(&step.y1, ev1.forces.gas);
        let y1 = self.y;
        self.observe(self.t, &y1, ev1);
        Ok(())
    }

    /// Add rows to the history: a sample, the state before an impact, or one row for each
    /// event pushed since the last event row (a transition may push several).
    pub(super) fn record(&mut self, t: f64, y: &Full<N>, ev: &Evaluation, point: Point) {
        let drag = self.drag_at(t, ev.forces.tyre);
        let sample = row(t, y, ev, self.discrete(), drag, Row::Sample);
        // Every row the history shows bounds the peaks the summary reports.
        let made = || sample;
        self.tracker.observe_landing_peak(ev.forces.strut, &made);
        self.tracker.observe_tyre(ev.forces.tyre, &made);
        match point {
            Point::Sample => self.push_sample(sample),
            Point::BeforeImpact => {
                self.check_energy(y, ev.forces.gas);
                self.push_sample(Sample {
                    row: Row::BeforeImpact,
                    ..sample
                });
            }
            Point::Event => {
                self.check_energy(y, ev.forces.gas);
                for i in self.events_recorded.min(self.events.len())..self.events.len() {
                    let kind = self.events[i].kind;
                    self.push_sample(Sample {
                        row: Row::Event(kind),
                        ..sample
                    });
                }
                self.events_recorded = self.events.len();
            }
        }
    }

    /// The discrete state now, as a row shows it.
    pub(super) fn discrete(&self) -> Discrete {
        Discrete {
            mode: self.mode,
            on_ground: self.on_ground,
            hold: self.hold,
        }
    }

    /// Append a row to the history; its drag bounds the fore-aft extrema.
    pub(super) fn push_sample(&mut self, sample: Sample) {
        if let Some(fa) = self.fore_aft.as_mut() {
            fa.observe_row(&sample);
        }
        self.samples.push(sample);
    }

    /// Write the rows of the extrema into the history and their events into the events,
    /// each after the rows and events at its instant.
    pub(super) fn insert_extremum_rows(&mut self) {
        let mut rows = self.tracker.peak_rows();
        rows.extend(self.wheel_extremum_rows());
        rows.sort_by(|a, b| a.1.time.total_cmp(&b.1.time));
        for (kind, mut sample) in rows {
            sample.row = Row::Event(kind);
            let at = self.samples.partition_point(|s| s.time <= sample.time);
            self.samples.insert(at, sample);
            let at = self.events.partition_point(|e| e.time <= sample.time);
            self.events.insert(
                at,
                Event {
                    time: sample.time,
                    kind,
                    stroke: sample.stroke,
                    stroke_rate: sample.stroke_rate,
                    strut_force: sample.strut_force,
                    tyre_force: sample.tyre_force,
                },
            );
        }
    }

    /// Track the largest energy residual, at step ends and event points, where the gas force
    /// `gas_force` [N] is at hand.
    pub(super) fn check_energy(&mut self, y: &Full<N>, gas_force: f64) {
        let gas = self.gear.gas().energy_at_force(y.stroke(), gas_force);
        let residual = self.residual(y, gas);
        self.tracker.residual_max = self.tracker.residual_max.max(residual.abs());
    }

    /// The account's terms that close it, summed with the gas energy `gas` [J]: everything the
    /// touch-down energy went into, and the friction's work [J].
    fn booked(&self, y: &Full<N>, gas: f64) -> (f64, f64) {
        let a = self.gear.aircraft();
        let (m_u, m_l, g) = (a.upper_mass(), a.lower_mass(), a.gravity());
        let kinetic = 0.5 * (m_u * y[V_U] * y[V_U] + m_l * y[V_L] * y[V_L]);
        let potential = -g * (m_u * y[X_U] + m_l * y[X_L]);
        let friction_work = self.friction_work_at(y, gas);
        let total = kinetic
            + potential
            + gas
            + y[TYRE_WORK]
            + y[VALVE_WORK]
            + y[LIFT_WORK]
            + self.impact_loss
            + self.stick_loss
            + friction_work
            + y[STOP_WORK];
        (total, friction_work)
    }

    /// The imbalance over the energy scale at `y` with the gas energy `gas` [J] (with spin-up,
    /// plus the fore-aft account's over its own): what each step checks, without the rest of
    /// the account.
    fn residual(&self, y: &Full<N>, gas: f64) -> f64 {
        let a = self.gear.aircraft();
        let initial = a.touchdown_energy();
        let scale = initial.max(a.total_weight() * self.gear.stroke_limit());
        let vertical = (self.booked(y, gas).0 - initial) / scale;
        match &self.fore_aft {
            None => vertical,
            Some(fa) => vertical + fa.residual(),
        }
    }

    pub(super) fn account(&self, y: &Full<N>) -> EnergyAccount {
        let a = self.gear.aircraft();
        let (m_u, m_l, g) = (a.upper_mass(), a.lower_mass(), a.gravity());
        let tyre_stored = self.gear.tyre().stored_energy(y[X_L]);
        let stop_stored =
            self.gear
                .stops()
                .stored_energy(self.in_stop, y.stroke(), self.gear.stroke_limit());
        let gas = self.gear.gas().energy(y.stroke());
        let (_, friction_work) = self.booked(y, gas);
        EnergyAccount {
            initial_kinetic: a.touchdown_energy(),
            kinetic: 0.5 * (m_u * y[V_U] * y[V_U] + m_l * y[V_L] * y[V_L]),
            potential: -g * (m_u * y[X_U] + m_l * y[X_L]),
            gas,
            tyre_stored,
            lift_work: y[LIFT_WORK],
            valve_dissipation: y[VALVE_WORK],
            tyre_dissipation: y[TYRE_WORK] - tyre_stored,
            impact_loss: self.impact_loss,
            stick_loss: self.stick_loss,
            friction_work,
            stop_stored,
            stop_dissipation: y[STOP_WORK] - stop_stored,
            fore_aft: self.fore_aft.as_ref().map(|fa| fa.energy()),
            residual: self.residual(y, gas),
        }
    }
}
