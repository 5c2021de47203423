//! The driver's side of spin-up and springback: it carries the fore-aft integration
//! ([`super::fore_aft`]) along each accepted piece of the vertical motion, settles the grip at
//! the vertical switches, and gives the fore-aft rows and events their vertical state.

use touchdown_core::{Control, Damper, Friction, GasSpring, Lift, Tyre};

use super::fore_aft::{Budget, EXTREMUM_KINDS, FORWARD_SLOTS, GripEvent};
use super::record::row;
use super::{Driver, Full, V_L, X_L};
use crate::rk;
use crate::settings::SolveError;
use crate::spin_up::Drag;
use crate::{EventKind, Row, Sample};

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
    /// The fore-aft state at `t` [s] of the piece under way, for a row whose tyre force is
    /// `tyre` [N]; `None` without spin-up.
    pub(super) fn drag_at(&self, t: f64, tyre: f64) -> Option<Drag> {
        self.fore_aft
            .as_ref()
            .map(|fa| fa.drag_at(t, normal_load(tyre)))
    }

    /// Carry the fore-aft motion across the accepted vertical piece `step`; returns the grip's
    /// switches inside it, for their rows.
    pub(super) fn advance_wheel(
        &mut self,
        step: &rk::Step<N>,
    ) -> Result<Vec<GripEvent>, SolveError> {
        let gear = self.gear;
        let budget = Budget {
            max_steps: self.settings.max_steps,
            vertical: self.steps + self.rejected + self.stops,
        };
        let Some(fa) = self.fore_aft.as_mut() else {
            return Ok(Vec::new());
        };
        let tyre = gear.tyre();
        let on_ground = self.on_ground;
        let normal = |t: f64| {
            if !on_ground {
                return 0.0;
            }
            let theta = if step.h == 0.0 {
                1.0
            } else {
                (t - step.t0) / step.h
            };
            normal_load(tyre.contact_force(
                step.interpolate_component(theta, X_L),
                step.interpolate_component(theta, V_L),
            ))
        };
        let min_step = 1e-13 * step.t1().abs().max(self.settings.duration);
        fa.advance(step.t1(), &normal, min_step, budget)?;
        let events = std::mem::take(&mut fa.events);
        self.make_extremum_rows(&|t| step.at(t));
        Ok(events)
    }

    /// Settle the grip at the current point after a vertical switch (a lift-off, a contact,
    /// an impact can change the normal load at once), pushing a skid if the rolling tyre can
    /// no longer hold its drag.
    pub(super) fn settle_grip(&mut self) -> Result<(), SolveError> {
        if self.fore_aft.is_none() {
            return Ok(());
        }
        let ev = self.evaluate(self.mode, self.t, &self.y);
        let (t, on_ground) = (self.t, self.on_ground);
        let event = match self.fore_aft.as_mut() {
            Some(fa) => fa.settle(t, normal_load(ev.forces.tyre), on_ground)?,
            None => None,
        };
        if let Some(kind) = event {
            self.push_event(kind, &ev)?;
        }
        let y = self.y;
        self.make_extremum_rows(&|_| y);
        Ok(())
    }

    /// Push the grip's switches of a piece, each with its row: the vertical state from the
    /// piece's dense output `step`, the fore-aft state after the switch.
    pub(super) fn record_grip_event(
        &mut self,
        step: &rk::Step<N>,
        event: &GripEvent,
    ) -> Result<(), SolveError> {
        let y = step.at(event.time);
        let ev = self.evaluate(self.mode, event.time, &y);
        self.push_event_at(event.kind, event.time, &y, &ev)?;
        let sample = row(
            event.time,
            &y,
            &ev,
            self.discrete(),
            Some(event.drag),
            Row::Event(event.kind),
        );
        self.push_sample(sample);
        self.events_recorded = self.events.len();
        Ok(())
    }

    /// Make the history rows of the fore-aft extrema found since the last call, the vertical
    /// state at each from `vertical(t)`.
    fn make_extremum_rows(&mut self, vertical: &dyn Fn(f64) -> Full<N>) {
        let Some(fa) = self.fore_aft.as_ref() else {
            return;
        };
        let mut made = [None; EXTREMUM_KINDS.len()];
        for (slot, e) in fa.extrema.iter().enumerate() {
            if let Some(e) = e
                && e.row.is_none()
            {
                let y = vertical(e.time);
                let ev = self.evaluate(self.mode, e.time, &y);
                made[slot] = Some(row(
                    e.time,
                    &y,
                    &ev,
                    self.discrete(),
                    Some(e.drag),
                    Row::Sample,
                ));
            }
        }
        if let Some(fa) = self.fore_aft.as_mut() {
            for (e, sample) in fa.extrema.iter_mut().zip(made) {
                if let (Some(e), Some(sample)) = (e, sample) {
                    e.row = Some(sample);
                }
            }
        }
    }

    /// The rows of the fore-aft extrema, each with its event kind.
    pub(super) fn wheel_extremum_rows(&self) -> Vec<(EventKind, Sample)> {
        let Some(fa) = self.fore_aft.as_ref() else {
            return Vec::new();
        };
        EXTREMUM_KINDS
            .iter()
            .zip(&fa.extrema)
            .enumerate()
            // No forward row where the load never pointed forward.
            .filter(|(slot, (_, e))| {
                !FORWARD_SLOTS.contains(slot) || e.is_some_and(|e| e.value > 0.0)
            })
            .filter_map(|(_, (kind, e))| e.and_then(|e| e.row).map(|row| (*kind, row)))
            .collect()
    }
}

/// The tyre's normal load [N] from its force: a tyre in tension holds no friction.
pub(super) fn normal_load(tyre: f64) -> f64 {
    tyre.max(0.0)
}
