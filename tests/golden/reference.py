#!/usr/bin/env python3
"""An independent reference integrator for podia's golden values (tests/golden/README.md).

Written from docs/model.md's equations alone: it imports nothing of podia and shares no code
with it. Classical RK4 at a fixed step h (1e-5 by default) between events; every event is
located by bisection on the length of the step from its start (each bisection point is one
RK4 step of that length from the step's start), so every step the scheme takes is smooth:

- detach (l_n reaches l_max), reattach (the swing ray from the moving body point lands within
  l_max once the recovery time is over), the push/pull switch with the hysteresis band
  (m_n e sin theta_n - eps crosses 0, eps = switch_band = 1e-3), touch (a body point reaches
  the terrain), and
- every kink of the force profile Phi (the piece of Phi an attached foot is on changes).

After an event the state is taken a bisection tolerance (1e-13 in time) past it, the event is
applied (detach, then at once a reattach where the swing ray lands, since tau = 0; a new foot
pulls: the law at its angle e dtheta), and stepping goes on. Samples land on t = k sample_dt
exactly (a step is shortened to end there). The run measures are reduced from those samples
and the located events as docs/model.md §4 defines them.

Usage: reference.py CASE [--t-end T] [--h H] [--json OUT]   (CASE: walker2, crawl, bounce,
wavy-fine; the parameters below are the presets' values, the foot angles the start that
podia's preset draws, passed to podia as an explicit theta0). Needs numpy only.
"""
import argparse
import json
import math
import sys

import numpy as np

# ---- the cases: every parameter spelled out (presets' values, docs/model.md §2 defaults) ----

TEN_FEET = dict(feet=10, spacing=1.0, mg=1.5, gamma=50.0, cx=1.0, cy=1.0, cb=10.0, y0=1.0)
DEFAULTS = dict(l_min=1.0, l_max=2.0, l_o=1.5, l_c=1.9, kp=1.0, dtheta=math.pi / 6, direction=1.0,
                tau=0.0, beta0=0.0, switch_band=1e-3, sample_dt=0.05, terrain="flat",
                wave_amplitude=0.2, wave_length=1.0, beta_max=0.5, order_eps=math.pi / 50)
# the ten-foot presets' start (seed 14), as podia's run.json reports it in theta0_used
THETA_SEED14 = [-0.27138456819219714, 0.8118497359471408, 0.5384933517439727, 0.8760053287285577,
                0.7950528275881579, 1.0159533026027932, -0.6018038165973111, -0.10099188859410041,
                -0.2565877397278273, 0.7285579331503812]

CASES = {
    "walker2": dict(preset="walker2", feet=2, spacing=0.0, fmax=2.0, mg=1.0, gamma=10.0, cx=1.0,
                    cy=1.0, cb=10.0, y0=1.0, theta0=[math.pi / 6, -math.pi / 6], t_end=10.0),
    "crawl": dict(TEN_FEET, preset="crawl", fmax=1.0, theta0=THETA_SEED14, t_end=5.0),
    "bounce": dict(TEN_FEET, preset="bounce", fmax=1.35, theta0=THETA_SEED14, t_end=5.0),
    "wavy-fine": dict(TEN_FEET, preset="wavy-fine", fmax=1.0, theta0=THETA_SEED14, t_end=5.0,
                      terrain="wavy", wave_amplitude=0.2, wave_length=1.0),
}


class Star:
    def __init__(self, case):
        p = dict(DEFAULTS)
        p.update(case)
        self.p = p
        self.N = N = int(p["feet"])
        self.d = p["spacing"]
        self.dn = (np.arange(N) - (N - 1) / 2.0) * self.d
        self.fmax = np.full(N, float(p["fmax"]))
        self.mu = p["mg"] / p["gamma"]
        D = p.get("body_length", N * self.d)
        self.I = 0.04 * self.mu * D * D
        self.lmin, self.lmax, self.lo, self.lc = p["l_min"], p["l_max"], p["l_o"], p["l_c"]
        self.L = self.lmax - self.lmin
        self.Delta = self.lmax - self.lc
        self.e = p["direction"]
        self.eps = p["switch_band"]
        self.lmid = 0.5 * (self.lmin + self.lmax)
        self.rise, self.fall = 1.0 / (self.L - self.Delta), 1.0 / self.Delta
        self.swing = np.array([self.e * math.sin(p["dtheta"]), -math.cos(p["dtheta"])])

    # -- terrain: height and the first contact of a ray ------------------------------------
    def height(self, x):
        if self.p["terrain"] == "flat":
            return np.zeros_like(x)
        a, lam = self.p["wave_amplitude"], self.p["wave_length"]
        return a * np.sin(2 * math.pi * x / lam)

    def ray(self, px, py, ux, uy, smax):
        """Distance along the unit ray (ux, uy) from (px, py) to its first contact with the
        terrain, or inf if none within smax (plus a margin)."""
        if self.p["terrain"] == "flat":
            return py / -uy if uy < 0 else math.inf
        f = lambda s: py + s * uy - float(self.height(np.array(px + s * ux)))
        ds, s0, f0 = 1e-3, 0.0, f(0.0)
        if f0 <= 0:
            return 0.0
        while s0 < smax + 0.5:
            s1 = s0 + ds
            f1 = f(s1)
            if f1 <= 0:  # bisection to the crossing
                a, b = s0, s1
                for _ in range(60):
                    m = 0.5 * (a + b)
                    if f(m) > 0:
                        a = m
                    else:
                        b = m
                return 0.5 * (a + b)
            s0, f0 = s1, f1
        return math.inf

    # -- forces -----------------------------------------------------------------------------
    def phi(self, s):
        return np.maximum(0.0, np.minimum(s / (self.L - self.Delta), (self.L - s) / self.Delta))

    def geometry(self, u, feet):
        x, y, b = u[0], u[1], u[2]
        c, s = math.cos(b), math.sin(b)
        px = x + self.dn * c
        py = y + self.dn * s
        vx = px - feet["gx"]
        vy = py - feet["gy"]
        l = np.hypot(vx, vy)
        return c, s, px, py, vx, vy, l

    def rhs(self, u, feet):
        """The rates of (x, y, beta, x', y', beta', W), the feet held fixed. Plain floats:
        ten feet are too few for numpy to pay its way. feet["on"] lists the attached feet as
        (d_n, G_n.x, G_n.y, m_n, m_n F_max,n)."""
        x, y, vxb, vyb, w = u[0], u[1], u[3], u[4], u[5]
        c, s = math.cos(u[2]), math.sin(u[2])
        lmid, hL, L, rise, fall = self.lmid, 0.5 * self.L, self.L, self.rise, self.fall
        kp, lo = self.p["kp"], self.lo
        fx = fy = tq = pa = 0.0
        for dn, gx, gy, m, mf in feet["on"]:
            dnc, dns = dn * c, dn * s
            vx, vy = x + dnc - gx, y + dns - gy
            l = math.sqrt(vx * vx + vy * vy)
            sarg = m * (l - lmid) + hL  # l - l_min pushing, l_max - l pulling
            phi = min(sarg * rise, (L - sarg) * fall)
            fa = mf * phi if phi > 0.0 else 0.0  # m F_max Phi
            g = (fa - kp * (l - lo)) / l  # F_n / l_n
            fx += g * vx
            fy += g * vy
            tq += dnc * g * vy - dns * g * vx
            pa += fa * (vx * (vxb - dns * w) + vy * (vyb + dnc * w)) / l
        ax = (-self.p["cx"] * vxb + fx) / self.mu
        ay = (-self.p["cy"] * vyb + fy - self.p["mg"]) / self.mu
        if self.I > 0:
            return np.array([vxb, vyb, w, ax, ay, (-self.p["cb"] * w + tq) / self.I, pa])
        return np.array([vxb, vyb, 0.0, ax, ay, 0.0, pa])

    def rk4(self, u, h, feet):
        k1 = self.rhs(u, feet)
        k2 = self.rhs(u + 0.5 * h * k1, feet)
        k3 = self.rhs(u + 0.5 * h * k2, feet)
        k4 = self.rhs(u + h * k3, feet)
        return u + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)

    # -- events -----------------------------------------------------------------------------
    def signature(self, t, u, feet):
        """The discrete state the event functions name: for each attached foot whether it
        must detach or switch and the piece of Phi it is on; for each detached foot whether it
        may reattach; and whether a body point touches. Any change inside a step is an event."""
        c, s = math.cos(u[2]), math.sin(u[2])
        lmid, hL, L, LD = self.lmid, 0.5 * self.L, self.L, self.L - self.Delta
        flat = self.p["terrain"] == "flat"
        code = []
        for dn, att, gx, gy, m, ready in feet["all"]:
            px, py = u[0] + dn * c, u[1] + dn * s
            touch = (py <= 0.0) if flat else (self.height(px) - py >= 0)
            if att:
                vx, vy = px - gx, py - gy
                l = math.sqrt(vx * vx + vy * vy)
                sarg = m * (l - lmid) + hL
                piece = (sarg >= 0) + (sarg >= LD) + (sarg >= L)
                code.append(1 + 2 * (l - self.lmax >= 0) + 4 * (m * self.e * (-vx / l) - self.eps >= 0)
                            + 8 * piece + 64 * touch)
            else:
                re = t - ready >= 0 and self.lmax - self.ray(px, py, *self.swing, self.lmax) >= 0
                code.append(32 * re + 64 * touch)
        return tuple(code)


def refresh(star, feet):
    """The lists rhs() and signature() read, after the feet changed."""
    feet["all"] = [(float(star.dn[n]), bool(feet["att"][n]), float(feet["gx"][n]), float(feet["gy"][n]),
                    float(feet["m"][n]), float(feet["ready"][n])) for n in range(star.N)]
    feet["on"] = [(float(star.dn[n]), float(feet["gx"][n]), float(feet["gy"][n]), float(feet["m"][n]),
                   float(feet["m"][n] * star.fmax[n])) for n in range(star.N) if feet["att"][n]]


def new_feet(star, t, u, theta0):
    N = star.N
    feet = dict(att=np.zeros(N, bool), gx=np.zeros(N), gy=np.zeros(N), m=np.ones(N),
                ready=np.zeros(N), since=np.full(N, -1.0))
    c, s = math.cos(u[2]), math.sin(u[2])
    for n in range(N):
        px, py = u[0] + star.dn[n] * c, u[1] + star.dn[n] * s
        ux, uy = math.sin(theta0[n]), -math.cos(theta0[n])
        r = star.ray(px, py, ux, uy, star.lmax)
        if r <= star.lmax:
            feet["att"][n] = True
            feet["gx"][n], feet["gy"][n] = px + r * ux, py + r * uy
            feet["m"][n] = -1.0 if star.e * math.sin(theta0[n]) > 0 else 1.0
            feet["since"][n] = -1.0  # the first, partial stroke never counts
        else:
            feet["ready"][n] = t + star.p["tau"]
            feet["gx"][n], feet["gy"][n] = px, py - 1.0  # unused while detached
    refresh(star, feet)
    return feet


def apply_events(star, t, u, feet, log):
    """Apply every event whose function is >= 0 at (t, u), until none is."""
    for _ in range(10 * star.N + 10):
        c, s, px, py, vx, vy, l = star.geometry(u, feet)
        att, m = feet["att"], feet["m"]
        changed = False
        if np.any(star.height(px) - py >= 0):
            raise RuntimeError(f"touch at t = {t}")
        for n in range(star.N):
            if att[n] and l[n] - star.lmax >= 0:
                att[n] = False
                feet["ready"][n] = t + star.p["tau"]
                log["detach"].append((t, n))
                if feet["since"][n] >= 0:
                    log["strokes"].append((feet["since"][n], t))
                changed = True
            elif att[n] and m[n] * star.e * (-vx[n] / l[n]) - star.eps >= 0:
                m[n] = -m[n]
                log["switch"] += 1
                changed = True
            elif not att[n] and t - feet["ready"][n] >= 0:
                r = star.ray(px[n], py[n], *star.swing, star.lmax)
                if star.lmax - r >= 0:
                    att[n] = True
                    feet["gx"][n] = px[n] + r * star.swing[0]
                    feet["gy"][n] = py[n] + r * star.swing[1]
                    sin_t = -(px[n] - feet["gx"][n]) / r
                    m[n] = -1.0 if star.e * sin_t > 0 else 1.0
                    feet["since"][n] = t
                    log["attach"] += 1
                    changed = True
        if not changed:
            refresh(star, feet)
            return
    raise RuntimeError(f"events do not settle at t = {t}")


def piece_of(sig):
    return tuple(b // 8 % 4 for b in sig)


def integrate(case, h=1e-5, t_end=None, tol=1e-13):
    star = Star(case)
    p = star.p
    t_end = p["t_end"] if t_end is None else t_end
    u = np.array([0.0, float(star.height(np.array(0.0))) + p["y0"], p["beta0"], 0, 0, 0, 0])
    feet = new_feet(star, 0.0, u, p["theta0"])
    log = dict(detach=[], strokes=[], switch=0, attach=0, located=0, kinks=0)
    apply_events(star, 0.0, u, feet, log)
    sdt = p["sample_dt"]
    samples = []

    def sample(t, u):
        c, s, px, py, vx, vy, l = star.geometry(u, feet)
        ang = np.where(feet["att"], np.arctan2(-vx, vy), star.e * p["dtheta"])
        samples.append(dict(t=t, x=u[0], y=u[1], beta=u[2], W=u[6], theta=ang.tolist(),
                            pulling=int(np.sum(feet["att"] & (feet["m"] < 0)))))

    t, k = 0.0, 0
    sample(t, u)
    k = 1
    while k * sdt <= t_end + 1e-12:
        ts = k * sdt
        step = min(h, ts - t)
        to_sample = step == ts - t
        sig0 = star.signature(t, u, feet)
        u1 = star.rk4(u, step, feet)
        if star.signature(t + step, u1, feet) != sig0:
            lo, hi = 0.0, step
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                if star.signature(t + mid, star.rk4(u, mid, feet), feet) != sig0:
                    hi = mid
                else:
                    lo = mid
            u = star.rk4(u, hi, feet)
            t = t + hi
            sig1 = star.signature(t, u, feet)
            if piece_of(sig1) != piece_of(sig0):
                log["kinks"] += 1
            log["located"] += 1
            apply_events(star, t, u, feet, log)
            if abs(u[2]) > p["beta_max"]:
                raise RuntimeError(f"tilt at t = {t}")
            if to_sample and hi == step:
                sample(ts, u)
                k += 1
            continue
        u, t = u1, (ts if to_sample else t + step)
        if abs(u[2]) > p["beta_max"]:
            raise RuntimeError(f"tilt at t = {t}")
        if to_sample:
            sample(ts, u)
            k += 1
    return star, samples, log, u


def measures(star, samples, log, t_end):
    """docs/model.md §4, over the default windows for this t_end: metric the last fifth,
    spectrum and strokes the second half; a window holds the samples inside it."""
    p = star.p
    t = np.array([s["t"] for s in samples])
    x = np.array([s["x"] for s in samples])
    y = np.array([s["y"] for s in samples])
    W = np.array([s["W"] for s in samples])
    inside = lambda a, b: np.nonzero((t >= a - 1e-9) & (t <= b + 1e-9))[0]
    mw = inside(0.8 * t_end, t_end)
    sw = inside(0.5 * t_end, t_end)
    i0, i1 = mw[0], mw[-1]
    xd = x[i1] - x[i0]
    out = dict(x_displacement=xd, mean_speed=star.e * xd / (t[i1] - t[i0]),
               mean_height=float(y[mw].mean()), cost_of_transport=(W[i1] - W[i0]) / abs(xd))
    ps = []
    for i in mw:
        a = np.sort(samples[i]["theta"])
        nc = 1 + int(np.sum(np.diff(a) > p["order_eps"]))
        ps.append(min(1.0, 2.0 / nc))
    out["mean_p"] = float(np.mean(ps))
    out["pull_fraction"] = float(np.mean([samples[i]["pulling"] / star.N for i in mw]))
    ys = y[sw] - y[sw].mean()
    out["y_std"] = float(np.sqrt(np.mean(ys * ys)))
    a, b = 0.5 * t_end, t_end
    st = [e - s for s, e in log["strokes"] if s >= a - 1e-12 and e <= b + 1e-12]
    out["strokes"] = len(st)
    out["mean_stroke"] = float(np.mean(st)) if st else math.nan
    out["steps"] = len(log["detach"])
    out["max_abs_beta_sampled"] = float(np.max(np.abs([s["beta"] for s in samples])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--t-end", type=float)
    ap.add_argument("--h", type=float, default=1e-5)
    ap.add_argument("--json")
    a = ap.parse_args()
    star, samples, log, u = integrate(CASES[a.case], h=a.h, t_end=a.t_end)
    t_end = a.t_end if a.t_end is not None else CASES[a.case]["t_end"]
    res = dict(case=a.case, h=a.h, t_end=t_end, measures=measures(star, samples, log, t_end),
               samples=[{k: s[k] for k in ("t", "x", "y", "beta", "W")} for s in samples],
               counts=dict(located=log["located"], kinks=log["kinks"], switches=log["switch"],
                           attaches=log["attach"], detaches=len(log["detach"])),
               theta0=star.p["theta0"])
    text = json.dumps(res, indent=1)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text)
    else:
        print(json.dumps(res["measures"], indent=1), res["counts"], samples[-1])


if __name__ == "__main__":
    sys.exit(main())
