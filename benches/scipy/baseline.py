"""The reference landing integrated with SciPy's solve_ivp: the baseline that touchdown's
benchmark is compared with.

The same model as touchdown (docs/model.md): the 2-DOF gear with the polytropic gas spring, the
MR valve (Bingham plastic, Buckingham slit equation), the seed's lift, the linear tyre with
lift-off, and the strut's four modes with stick/slip and plastic impacts at the stops. Each
switch is a terminal solve_ivp event; the integration restarts after it, as a user of SciPy
would write it. Only what the reference scenario uses is implemented (MR valve, Bingham fluid,
constant yield stress, seed lift, linear tyre).

Usage: python3 baseline.py SCENARIO.toml [--repeat N] [--rtol R] [--atol A] [--max-step H]
Prints one JSON object: the metrics, the median wall time per landing (all of it, and the part
inside solve_ivp: the rest evaluates the forces on the 0.1 ms output grid for the peaks), and
the counts.
"""

import argparse
import json
import math
import statistics
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp


def build(scenario):
    a, gas, v, fl, c, ty = (scenario[k] for k in ("aircraft", "gas", "valve", "fluid", "control", "tyre"))
    if v["model"] != "mr" or fl["model"] != "bingham" or scenario["lift"]["model"] != "seed":
        sys.exit("baseline.py implements the MR valve, Bingham fluid and seed lift only")
    p = dict(
        m_u=a["upper_mass"], m_l=a["lower_mass"], v0=a["sink_speed"], g=a.get("gravity", 9.80665),
        A=gas["area"], p0=gas["pressure"], V0=gas["volume"], n=gas["polytropic_index"], S=gas["stroke"],
        A_h=v["hydraulic_area"], l_i=v["inactive_length"], l_mr=v["active_length"], h=v["gap"], d=v["diameter"],
        mu=fl["viscosity"], tau=c.get("yield_stress", 0.0) if c["model"] == "constant" else 0.0,
        k=ty["stiffness"], c=ty["damping"], tension=ty.get("tension", False),
    )
    p["M"] = p["m_u"] + p["m_l"]
    p["mu_red"] = p["m_u"] * p["m_l"] / p["M"]
    b = math.pi * p["d"]
    p["R_i"] = 12.0 * p["l_i"] / (b * p["h"] ** 3)
    p["R_mr"] = 12.0 * p["l_mr"] / (b * p["h"] ** 3)
    p["P_tau"] = p["tau"] * p["l_mr"] / p["h"]
    p["Fb"] = p["A_h"] * 2.0 * p["P_tau"]
    return p


def buckingham(p_tau, p_mu):
    """Largest root of P^3 - (3 P_tau + P_mu) P^2 + 4 P_tau^3 = 0 (trigonometric, polished)."""
    if p_tau <= 0.0:
        return p_mu
    if p_mu <= 0.0:
        return 2.0 * p_tau
    beta = p_mu / p_tau
    r = math.sqrt(1.0 + beta / 3.0)
    phi = math.acos(max(-1.0, min(1.0, -1.0 / r ** 3))) / 3.0
    x = 2.0 * r * math.cos(phi - 2.0 * math.pi / 3.0)
    for _ in range(3):  # Newton on x^3 - (3 + beta) x + 2
        fx = x ** 3 - (3.0 + beta) * x + 2.0
        x -= fx / (3.0 * x * x - 3.0 - beta)
    return 2.0 * p_tau / x


def gas_force(p, s):
    return p["A"] * p["p0"] * (p["V0"] / (p["V0"] - p["A"] * s)) ** p["n"]


def gas_energy(p, s):
    ratio = p["V0"] / (p["V0"] - p["A"] * s)
    m = p["n"] - 1.0
    return p["p0"] * p["V0"] * (math.log(ratio) if m == 0 else math.expm1(m * math.log(ratio)) / m)


def hydraulic(p, rate):
    q = p["A_h"] * abs(rate)
    drop = p["mu"] * p["R_i"] * q + buckingham(p["P_tau"], p["mu"] * p["R_mr"] * q)
    return math.copysign(p["A_h"] * drop, rate)


def tyre(p, x, v):
    if x < 0.0:
        return 0.0
    f = p["k"] * x + p["c"] * v
    return f if p["tension"] else max(f, 0.0)


def margin(p, x, v):
    return x if p["tension"] else min(x, x + p["c"] / p["k"] * v)


def forces(p, mode, t, y):
    x_u, v_u, x_l, v_l = y[0], y[1], y[2], y[3]
    W = p["M"] * p["g"]
    lift = (1.2 - 0.9 * math.tanh(3.0 * t)) * W
    f_t = tyre(p, x_l, v_l)
    s, rate = x_u - x_l, v_u - v_l
    f_g = gas_force(p, min(s, p["S"]))
    locking = p["mu_red"] * ((p["m_u"] * p["g"] - lift) / p["m_u"] - (p["m_l"] * p["g"] - f_t) / p["m_l"])
    if mode in (1, -1):
        speed = max(mode * rate, 0.0)
        f_h = hydraulic(p, mode * speed) if speed > 0.0 else mode * p["Fb"]
        f_s = f_g + f_h
        a_u = (p["m_u"] * p["g"] - lift - f_s) / p["m_u"]
        a_l = (p["m_l"] * p["g"] + f_s - f_t) / p["m_l"]
    else:
        f_h = 0.0
        f_s = locking
        a_u = a_l = (W - lift - f_t) / p["M"]
    return f_s, f_g, f_h, f_t, locking, a_u, a_l


def rhs(p, mode):
    def f(t, y):
        f_s, f_g, f_h, f_t, locking, a_u, a_l = forces(p, mode, t, y)
        power = f_h * (y[1] - y[3]) if mode in (1, -1) else 0.0
        return [y[1], a_u, y[3], a_l, power]
    return f


def guards(p, mode, contact):
    """Terminal events, each positive while the mode holds; (name, function)."""
    def make(fun):
        fun.terminal = True
        fun.direction = -1
        return fun
    out = []
    if mode == 0:
        out.append(("breakout", make(lambda t, y: gas_force(p, 0.0) + p["Fb"] - forces(p, mode, t, y)[4])))
    elif mode in (1, -1):
        out.append(("rate", make(lambda t, y: mode * (y[1] - y[3]))))
        if mode == 1:
            out.append(("bottom", make(lambda t, y: p["S"] - (y[0] - y[2]))))
        else:
            out.append(("top", make(lambda t, y: y[0] - y[2])))
    elif mode == 2:
        out.append(("slip", make(lambda t, y: p["Fb"] - abs(forces(p, mode, t, y)[4] - gas_force(p, y[0] - y[2])))))
    else:
        out.append(("release", make(lambda t, y: forces(p, mode, t, y)[4] - (gas_force(p, p["S"]) - p["Fb"]))))
    sign = 1.0 if contact else -1.0
    out.append(("contact", make(lambda t, y: sign * margin(p, y[2], y[3]))))
    return out


def settle(p, mode, t, y):
    f_s, f_g, f_h, f_t, locking, a_u, a_l = forces(p, mode, t, y)
    tol = 1e-10 * p["M"] * p["g"]
    if mode == 0 and locking > gas_force(p, 0.0) + p["Fb"] + tol:
        return 1
    if mode == 3 and locking < gas_force(p, p["S"]) - p["Fb"] - tol:
        return -1
    if mode == 2 and abs(locking - f_g) > p["Fb"] + tol:
        return 1 if locking - f_g > 0 else -1
    return mode


def land(p, duration=1.0, rtol=1e-9, atol=1e-10, max_step=0.05, grid=1e-4):
    t, y = 0.0, np.array([0.0, p["v0"], 0.0, p["v0"], 0.0])
    mode, contact = settle(p, 0, 0.0, y), True
    ts, ys, ms = [], [], []
    first_end, events, steps = None, 0, 0
    solving = 0.0  # time inside solve_ivp [s]; the rest is the metrics on the output grid
    while t < duration and events < 10_000:
        named = guards(p, mode, contact)
        t_eval = np.arange(math.ceil(t / grid) * grid, duration, grid)
        started = time.perf_counter()
        sol = solve_ivp(rhs(p, mode), (t, duration), y, method="RK45", rtol=rtol, atol=atol,
                        events=[g for _, g in named], t_eval=t_eval, max_step=max_step)
        solving += time.perf_counter() - started
        steps += sol.t.size
        ts.extend(sol.t); ys.extend(sol.y.T); ms.extend([mode] * sol.t.size)
        if sol.status != 1:
            t = duration
            break
        hit = min((sol.t_events[i][0], i) for i in range(len(named)) if sol.t_events[i].size)
        t, y = hit[0], sol.y_events[hit[1]][0].copy()
        name = named[hit[1]][0]
        events += 1
        ts.append(t); ys.append(y.copy()); ms.append(mode)
        if name == "breakout":
            mode = 1
        elif name == "release":
            mode = -1
        elif name == "slip":
            f = forces(p, mode, t, y)
            mode = 1 if f[4] - f[1] > 0 else -1
        elif name == "rate":
            v = (p["m_u"] * y[1] + p["m_l"] * y[3]) / p["M"]
            y[1] = y[3] = v
            f = forces(p, 2, t, y)
            load = f[4] - f[1]
            if mode == 1 and first_end is None:
                first_end = (t, y[0] - y[2], gas_energy(p, y[0] - y[2]) + y[4])
            mode = 2 if (abs(load) <= p["Fb"] and p["Fb"] > 0) else (1 if load > 0 else -1)
        elif name in ("top", "bottom"):
            if name == "bottom" and first_end is None:
                first_end = (t, p["S"], gas_energy(p, p["S"]) + y[4])
            v = (p["m_u"] * y[1] + p["m_l"] * y[3]) / p["M"]
            y[1] = y[3] = v
            y[0] = y[2] + (0.0 if name == "top" else p["S"])
            mode = 0 if name == "top" else 3
        else:
            contact = not contact
        mode = settle(p, mode, t, y)
        ts.append(t); ys.append(y.copy()); ms.append(mode)
    ys = np.array(ys)
    stroke = ys[:, 0] - ys[:, 2]
    # The first time of the maximum: a stuck strut holds it on a plateau.
    i_max = int(np.argmax(stroke >= stroke.max() - 1e-10))
    strut = np.array([forces(p, m, tt, yy)[0] for tt, yy, m in zip(ts, ys, ms)])
    tyre_f = np.array([tyre(p, yy[2], yy[3]) for yy in ys])
    in_first = np.array(ts) <= first_end[0]
    f_max = strut[in_first].max()
    return dict(
        stroke_max=float(stroke[i_max]),
        time_of_stroke_max=float(ts[i_max]),
        strut_force_max=float(f_max),
        tyre_force_max=float(tyre_f.max()),
        upper_displacement_max=float(ys[:, 0].max()),
        upper_velocity_min=float(ys[:, 1].min()),
        efficiency=float(first_end[2] / (f_max * first_end[1])),
        events=events,
        points=steps,
        solve_seconds=solving,
    )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--max-step", type=float, default=0.05)
    args = ap.parse_args()
    with open(args.scenario, "rb") as fh:
        p = build(tomllib.load(fh))
    times, solves = [], []
    for _ in range(args.repeat):
        start = time.perf_counter()
        metrics = land(p, rtol=args.rtol, atol=args.atol, max_step=args.max_step)
        times.append(time.perf_counter() - start)
        solves.append(metrics.pop("solve_seconds"))
    metrics["median_seconds"] = statistics.median(times)
    metrics["median_solve_seconds"] = statistics.median(solves)
    metrics["repeat"] = args.repeat
    metrics["rtol"], metrics["atol"] = args.rtol, args.atol
    # JSON has no infinity: no step bound is null.
    metrics["max_step"] = args.max_step if math.isfinite(args.max_step) else None
    metrics["scipy"] = __import__("scipy").__version__
    print(json.dumps(metrics))


if __name__ == "__main__":
    main()
