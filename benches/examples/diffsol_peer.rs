//! The reference landing integrated with diffsol, a compiled ODE library with root finding:
//! the compiled peer that touchdown's benchmark is compared with, beside the SciPy baseline
//! (`benches/scipy/baseline.py`), whose model, modes, guards and outputs it repeats line for line.
//!
//! The same model as touchdown (docs/model.md): the 2-DOF gear with the polytropic gas spring,
//! the MR valve (Bingham plastic, Buckingham slit equation), the seed's lift, the linear tyre
//! with lift-off, and the strut's modes with stick/slip and plastic impacts at the stops. Each
//! switch is a root of diffsol's explicit Runge-Kutta solver (Tsitouras 5(4), `tsit45`); at a
//! root the caller applies the jump, resets the state and steps on, as a user of diffsol would
//! write it. The peaks are read on a 0.1 ms output grid interpolated from the steps. Only what
//! the reference scenario uses is implemented (MR valve, Bingham fluid, constant yield stress,
//! seed lift, linear tyre); any other scenario is refused.
//!
//! Usage: `diffsol_peer SCENARIO.toml [--repeat N] [--rtol R] [--atol A]`. Prints one JSON
//! object: the metrics, the median wall time per landing (all of it, and the part inside
//! diffsol's steps with their root finding: the rest interpolates the output grid and reads the
//! peaks off it), and the counts, under the keys the SciPy baseline uses.

use std::cell::Cell;
use std::path::Path;
use std::time::Instant;

use diffsol::{NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector};
use touchdown::Scenario;
use touchdown::scenario::{ControlSpec, FluidSpec, LiftSpec, TyreSpec, ValveSpec};

type M = NalgebraMat<f64>;

/// The strut's modes: locked at the top, stroking in compression (+1) or extension (-1), stuck
/// mid-stroke, locked at the bottom.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Top,
    Compression,
    Extension,
    Stuck,
    Bottom,
}

impl Mode {
    fn stroking(self) -> Option<f64> {
        match self {
            Mode::Compression => Some(1.0),
            Mode::Extension => Some(-1.0),
            _ => None,
        }
    }
}

/// The parameters, as the SciPy baseline's `build` derives them.
#[derive(Debug, Clone, Copy)]
struct Params {
    m_u: f64,
    m_l: f64,
    v0: f64,
    g: f64,
    area: f64,
    p0: f64,
    v_gas: f64,
    n: f64,
    stroke: f64,
    a_h: f64,
    mu: f64,
    k: f64,
    c: f64,
    tension: bool,
    total: f64,
    reduced: f64,
    r_i: f64,
    r_mr: f64,
    p_tau: f64,
    breakaway: f64,
}

fn build(s: &Scenario) -> Result<Params, String> {
    let a = &s.aircraft;
    let gas = &s.gas;
    let ValveSpec::Mr {
        hydraulic_area,
        inactive_length,
        active_length,
        gap,
        diameter,
    } = s.valve.clone()
    else {
        return Err("the peer implements the MR valve only".into());
    };
    let Some(FluidSpec::Bingham { viscosity }) = s.fluid else {
        return Err("the peer implements the Bingham fluid only".into());
    };
    if !matches!(s.lift, LiftSpec::Seed {}) {
        return Err("the peer implements the seed's lift only".into());
    }
    let tau = match s.control {
        ControlSpec::Constant { yield_stress } => yield_stress,
        ControlSpec::Off {} => 0.0,
        _ => return Err("the peer implements a constant yield stress only".into()),
    };
    let TyreSpec::Linear {
        stiffness,
        damping,
        tension,
    } = s.tyre
    else {
        return Err("the peer implements the linear tyre only".into());
    };
    let b = std::f64::consts::PI * diameter;
    let p_tau = tau * active_length / gap;
    Ok(Params {
        m_u: a.upper_mass,
        m_l: a.lower_mass,
        v0: a.sink_speed,
        g: a.gravity,
        area: gas.area,
        p0: gas.pressure,
        v_gas: gas.volume,
        n: gas.polytropic_index,
        stroke: gas.stroke,
        a_h: hydraulic_area,
        mu: viscosity,
        k: stiffness,
        c: damping,
        tension,
        total: a.upper_mass + a.lower_mass,
        reduced: a.upper_mass * a.lower_mass / (a.upper_mass + a.lower_mass),
        r_i: 12.0 * inactive_length / (b * gap.powi(3)),
        r_mr: 12.0 * active_length / (b * gap.powi(3)),
        p_tau,
        breakaway: hydraulic_area * 2.0 * p_tau,
    })
}

/// Largest root of `P³ - (3 P_τ + P_μ) P² + 4 P_τ³ = 0`: trigonometric, polished by Newton.
fn buckingham(p_tau: f64, p_mu: f64) -> f64 {
    if p_tau <= 0.0 {
        return p_mu;
    }
    if p_mu <= 0.0 {
        return 2.0 * p_tau;
    }
    let beta = p_mu / p_tau;
    let r = (1.0 + beta / 3.0).sqrt();
    let phi = (-1.0 / r.powi(3)).clamp(-1.0, 1.0).acos() / 3.0;
    let mut x = 2.0 * r * (phi - 2.0 * std::f64::consts::PI / 3.0).cos();
    for _ in 0..3 {
        let fx = x.powi(3) - (3.0 + beta) * x + 2.0;
        x -= fx / (3.0 * x * x - 3.0 - beta);
    }
    2.0 * p_tau / x
}

impl Params {
    fn gas_force(&self, s: f64) -> f64 {
        self.area * self.p0 * (self.v_gas / (self.v_gas - self.area * s)).powf(self.n)
    }

    fn gas_energy(&self, s: f64) -> f64 {
        let ratio = self.v_gas / (self.v_gas - self.area * s);
        let m = self.n - 1.0;
        let factor = if m == 0.0 {
            ratio.ln()
        } else {
            (m * ratio.ln()).exp_m1() / m
        };
        self.p0 * self.v_gas * factor
    }

    fn hydraulic(&self, rate: f64) -> f64 {
        let q = self.a_h * rate.abs();
        let drop = self.mu * self.r_i * q + buckingham(self.p_tau, self.mu * self.r_mr * q);
        (self.a_h * drop).copysign(rate)
    }

    fn tyre(&self, x: f64, v: f64) -> f64 {
        if x < 0.0 {
            return 0.0;
        }
        let f = self.k * x + self.c * v;
        if self.tension { f } else { f.max(0.0) }
    }

    fn margin(&self, x: f64, v: f64) -> f64 {
        if self.tension {
            x
        } else {
            x.min(x + self.c / self.k * v)
        }
    }

    /// Strut, gas, valve and tyre forces, the locking load, and the two accelerations.
    fn forces(&self, mode: Mode, t: f64, y: &[f64]) -> Forces {
        let (x_u, v_u, x_l, v_l) = (y[0], y[1], y[2], y[3]);
        let weight = self.total * self.g;
        let lift = (1.2 - 0.9 * (3.0 * t).tanh()) * weight;
        let tyre = self.tyre(x_l, v_l);
        let (s, rate) = (x_u - x_l, v_u - v_l);
        let gas = self.gas_force(s.min(self.stroke));
        let locking = self.reduced
            * ((self.m_u * self.g - lift) / self.m_u - (self.m_l * self.g - tyre) / self.m_l);
        match mode.stroking() {
            Some(sign) => {
                let speed = (sign * rate).max(0.0);
                let hydraulic = if speed > 0.0 {
                    self.hydraulic(sign * speed)
                } else {
                    sign * self.breakaway
                };
                let strut = gas + hydraulic;
                Forces {
                    strut,
                    gas,
                    hydraulic,
                    locking,
                    a_u: (self.m_u * self.g - lift - strut) / self.m_u,
                    a_l: (self.m_l * self.g + strut - tyre) / self.m_l,
                }
            }
            None => {
                let a = (weight - lift - tyre) / self.total;
                Forces {
                    strut: locking,
                    gas,
                    hydraulic: 0.0,
                    locking,
                    a_u: a,
                    a_l: a,
                }
            }
        }
    }

    fn rhs(&self, mode: Mode, t: f64, y: &[f64], dy: &mut [f64]) {
        let f = self.forces(mode, t, y);
        dy[0] = y[1];
        dy[1] = f.a_u;
        dy[2] = y[3];
        dy[3] = f.a_l;
        dy[4] = if mode.stroking().is_some() {
            f.hydraulic * (y[1] - y[3])
        } else {
            0.0
        };
    }

    /// The mode's guard (positive while it holds) and the contact guard.
    fn guards(&self, mode: Mode, contact: bool, t: f64, y: &[f64], g: &mut [f64]) {
        let s = y[0] - y[2];
        g[0] = match mode {
            Mode::Top => self.gas_force(0.0) + self.breakaway - self.forces(mode, t, y).locking,
            Mode::Compression => y[1] - y[3],
            Mode::Extension => -(y[1] - y[3]),
            Mode::Stuck => {
                self.breakaway - (self.forces(mode, t, y).locking - self.gas_force(s)).abs()
            }
            Mode::Bottom => {
                self.forces(mode, t, y).locking - (self.gas_force(self.stroke) - self.breakaway)
            }
        };
        // A second guard of a stroking mode: its stop.
        let stop = match mode {
            Mode::Compression => self.stroke - s,
            Mode::Extension => s,
            _ => 1.0,
        };
        g[1] = stop;
        let sign = if contact { 1.0 } else { -1.0 };
        g[2] = sign * self.margin(y[2], y[3]);
    }

    fn settle(&self, mode: Mode, t: f64, y: &[f64]) -> Mode {
        let f = self.forces(mode, t, y);
        let tol = 1e-10 * self.total * self.g;
        match mode {
            Mode::Top if f.locking > self.gas_force(0.0) + self.breakaway + tol => {
                Mode::Compression
            }
            Mode::Bottom if f.locking < self.gas_force(self.stroke) - self.breakaway - tol => {
                Mode::Extension
            }
            Mode::Stuck if (f.locking - f.gas).abs() > self.breakaway + tol => {
                if f.locking - f.gas > 0.0 {
                    Mode::Compression
                } else {
                    Mode::Extension
                }
            }
            _ => mode,
        }
    }
}

struct Forces {
    strut: f64,
    gas: f64,
    hydraulic: f64,
    locking: f64,
    a_u: f64,
    a_l: f64,
}

/// One landing's metrics and counts, and the time inside diffsol's steps [s].
struct Landing {
    metrics: Vec<(&'static str, f64)>,
    events: usize,
    points: usize,
    steps: usize,
    evaluations: usize,
    solve_seconds: f64,
}

const NSTATES: usize = 5;
const GRID: f64 = 1e-4;

fn land(p: &Params, duration: f64, rtol: f64, atol: f64) -> Result<Landing, String> {
    let mode = Cell::new(p.settle(Mode::Top, 0.0, &[0.0, p.v0, 0.0, p.v0, 0.0]));
    let contact = Cell::new(true);
    let evaluations = Cell::new(0_usize);
    let v0 = p.v0;
    let problem = OdeBuilder::<M>::new()
        .rtol(rtol)
        .atol([atol])
        .h0(1e-4)
        .rhs(|y: &[f64], _: &[f64], t: f64, dy: &mut [f64]| {
            evaluations.set(evaluations.get() + 1);
            p.rhs(mode.get(), t, y, dy);
        })
        .root(
            |y: &[f64], _: &[f64], t: f64, g: &mut [f64]| {
                p.guards(mode.get(), contact.get(), t, y, g)
            },
            3,
        )
        .init(
            move |_: &[f64], _: f64, y: &mut [f64]| {
                y.copy_from_slice(&[0.0, v0, 0.0, v0, 0.0]);
            },
            NSTATES,
        )
        .build()
        .map_err(|e| format!("diffsol problem: {e}"))?;
    let mut solver = problem.tsit45().map_err(|e| format!("diffsol: {e}"))?;
    solver
        .set_stop_time(duration)
        .map_err(|e| format!("diffsol: {e}"))?;
    let mut points: Vec<(f64, [f64; NSTATES], Mode)> = Vec::new();
    let mut first_end: Option<(f64, f64, f64)> = None;
    let (mut events, mut steps) = (0_usize, 0_usize);
    let mut next_grid = 0_usize;
    let mut stepping = std::time::Duration::ZERO;
    let to_array = |v: &diffsol::NalgebraVec<f64>| -> [f64; NSTATES] {
        std::array::from_fn(|i| v.get_index(i))
    };
    // The grid points up to `t` (inclusive when `closed`), interpolated from the last step.
    let mut fill = |solver: &diffsol::ExplicitRk<'_, _>,
                    t: f64,
                    closed: bool,
                    m: Mode,
                    points: &mut Vec<(f64, [f64; NSTATES], Mode)>|
     -> Result<(), String> {
        loop {
            let tg = next_grid as f64 * GRID;
            if tg > t || (!closed && tg >= t) || tg >= duration {
                return Ok(());
            }
            let y = solver
                .interpolate(tg)
                .map_err(|e| format!("diffsol: {e}"))?;
            points.push((tg, to_array(&y), m));
            next_grid += 1;
        }
    };
    while events < 10_000 {
        let started = Instant::now();
        let reason = solver.step().map_err(|e| format!("diffsol: {e}"))?;
        stepping += started.elapsed();
        steps += 1;
        match reason {
            OdeSolverStopReason::InternalTimestep => {
                let t = solver.state().t;
                fill(&solver, t, true, mode.get(), &mut points)?;
            }
            OdeSolverStopReason::TstopReached => {
                fill(&solver, duration, false, mode.get(), &mut points)?;
                break;
            }
            OdeSolverStopReason::RootFound(t, index) => {
                // A guard rising through zero (after a restart at its zero) is not a switch:
                // the SciPy baseline's events take falling crossings only. The solver's state
                // is at the step's end, past the root.
                let end_t = solver.state().t;
                let end = to_array(solver.state().y);
                let mut g_end = [0.0; 3];
                p.guards(mode.get(), contact.get(), end_t, &end, &mut g_end);
                if g_end[index] > 0.0 {
                    fill(&solver, end_t, true, mode.get(), &mut points)?;
                    continue;
                }
                fill(&solver, t, false, mode.get(), &mut points)?;
                let mut y = to_array(&solver.interpolate(t).map_err(|e| format!("diffsol: {e}"))?);
                events += 1;
                points.push((t, y, mode.get()));
                let m = mode.get();
                let next = match (index, m) {
                    (2, _) => {
                        contact.set(!contact.get());
                        m
                    }
                    (0, Mode::Top) => Mode::Compression,
                    (0, Mode::Bottom) => Mode::Extension,
                    (0, Mode::Stuck) => {
                        let f = p.forces(m, t, &y);
                        if f.locking - f.gas > 0.0 {
                            Mode::Compression
                        } else {
                            Mode::Extension
                        }
                    }
                    (0, _) => {
                        // The stroke rate reached zero: the masses move together.
                        let v = (p.m_u * y[1] + p.m_l * y[3]) / p.total;
                        y[1] = v;
                        y[3] = v;
                        let f = p.forces(Mode::Stuck, t, &y);
                        let load = f.locking - f.gas;
                        if m == Mode::Compression && first_end.is_none() {
                            let s = y[0] - y[2];
                            first_end = Some((t, s, p.gas_energy(s) + y[4]));
                        }
                        if load.abs() <= p.breakaway && p.breakaway > 0.0 {
                            Mode::Stuck
                        } else if load > 0.0 {
                            Mode::Compression
                        } else {
                            Mode::Extension
                        }
                    }
                    (_, Mode::Compression) => {
                        if first_end.is_none() {
                            first_end = Some((t, p.stroke, p.gas_energy(p.stroke) + y[4]));
                        }
                        let v = (p.m_u * y[1] + p.m_l * y[3]) / p.total;
                        y[1] = v;
                        y[3] = v;
                        y[0] = y[2] + p.stroke;
                        Mode::Bottom
                    }
                    (_, _) => {
                        let v = (p.m_u * y[1] + p.m_l * y[3]) / p.total;
                        y[1] = v;
                        y[3] = v;
                        y[0] = y[2];
                        Mode::Top
                    }
                };
                let next = p.settle(next, t, &y);
                mode.set(next);
                points.push((t, y, next));
                let mut dy = [0.0; NSTATES];
                p.rhs(next, t, &y, &mut dy);
                let state = solver.state_mut();
                for i in 0..NSTATES {
                    state.y.set_index(i, y[i]);
                    state.dy.set_index(i, dy[i]);
                }
                *state.t = t;
                if t >= duration {
                    break;
                }
            }
        }
    }
    let solve_seconds = stepping.as_secs_f64();
    let first_end = first_end.ok_or("the first stroke never ended")?;
    let stroke = |y: &[f64; NSTATES]| y[0] - y[2];
    let stroke_max = points
        .iter()
        .map(|(_, y, _)| stroke(y))
        .fold(f64::MIN, f64::max);
    // The first time of the maximum: a stuck strut holds it on a plateau.
    let (t_max, _, _) = points
        .iter()
        .find(|(_, y, _)| stroke(y) >= stroke_max - 1e-10)
        .ok_or("no points")?;
    let strut_max = points
        .iter()
        .filter(|(t, ..)| *t <= first_end.0)
        .map(|(t, y, m)| p.forces(*m, *t, y).strut)
        .fold(f64::MIN, f64::max);
    let tyre_max = points
        .iter()
        .map(|(_, y, _)| p.tyre(y[2], y[3]))
        .fold(f64::MIN, f64::max);
    let x_u_max = points.iter().map(|(_, y, _)| y[0]).fold(f64::MIN, f64::max);
    let v_u_min = points.iter().map(|(_, y, _)| y[1]).fold(f64::MAX, f64::min);
    Ok(Landing {
        metrics: vec![
            ("stroke_max", stroke_max),
            ("time_of_stroke_max", *t_max),
            ("strut_force_max", strut_max),
            ("tyre_force_max", tyre_max),
            ("upper_displacement_max", x_u_max),
            ("upper_velocity_min", v_u_min),
            ("efficiency", first_end.2 / (strut_max * first_end.1)),
        ],
        events,
        points: points.len(),
        steps,
        evaluations: evaluations.get(),
        solve_seconds,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn run() -> Result<String, String> {
    let mut args = std::env::args().skip(1);
    let scenario = args
        .next()
        .ok_or("usage: diffsol_peer SCENARIO.toml [--repeat N] [--rtol R] [--atol A]")?;
    let (mut repeat, mut rtol, mut atol) = (5_usize, 1e-9, 1e-10);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        let bad = |e: std::num::ParseFloatError| format!("{flag} = {value:?}: {e}");
        match flag.as_str() {
            "--repeat" => {
                repeat = value
                    .parse()
                    .map_err(|e| format!("{flag} = {value:?}: {e}"))?
            }
            "--rtol" => rtol = value.parse().map_err(bad)?,
            "--atol" => atol = value.parse().map_err(bad)?,
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    let scenario = Scenario::load(Path::new(&scenario)).map_err(|e| e.to_string())?;
    let p = build(&scenario)?;
    let duration = scenario.simulation.duration;
    let (mut times, mut solves) = (Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let started = Instant::now();
        let landing = land(&p, duration, rtol, atol)?;
        times.push(started.elapsed().as_secs_f64());
        solves.push(landing.solve_seconds);
        last = Some(landing);
    }
    let landing = last.ok_or("no landing")?;
    let mut out = serde_json::Map::new();
    for (key, value) in &landing.metrics {
        out.insert((*key).to_string(), (*value).into());
    }
    out.insert("events".into(), landing.events.into());
    out.insert("points".into(), landing.points.into());
    out.insert("steps".into(), landing.steps.into());
    out.insert("evaluations".into(), landing.evaluations.into());
    out.insert("median_seconds".into(), median(times).into());
    out.insert("median_solve_seconds".into(), median(solves).into());
    out.insert("repeat".into(), repeat.max(1).into());
    out.insert("rtol".into(), rtol.into());
    out.insert("atol".into(), atol.into());
    out.insert("diffsol".into(), "0.20.3 (tsit45)".into());
    Ok(serde_json::Value::Object(out).to_string())
}

fn main() {
    match run() {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("diffsol_peer: {e}");
            std::process::exit(2);
        }
    }
}
