#!/usr/bin/env python3
"""The paper's rocket (Section III-A) solved outside mintime, by its optimal control's structure.

    python3 tools/rocket_relaxed/rocket_relaxed.py      # about 30 s, standard library only

s' = v, v' = (u - 0.02 v^2) / m, m' = -0.01 u^2; s: 0 -> 10, v: 0 -> 0, m(0) = 1, |u| <= 1,
v <= 1.7. The time-optimal control thrusts (u = 1) until v = 1.7, cruises on the speed limit
and brakes (u = -1) until v = 0. On the cruise the mean thrust must equal the drag; how it is
produced decides the mass:
  - a constant control u = drag burns almost nothing: the paper's T = 7.554110;
  - chattering between u = +1 and u = -1 with the same mean burns fuel at the largest rate
    (0.01 per second), so the rocket brakes lighter and stops sooner: T = 7.518886. No
    ordinary control attains this (the switching would have to be infinitely fast), but
    piecewise-constant controls on ever finer grids approach it from above.
The cruise length is found by bisection so that the rocket stops at s = 10, with RK4 at a
step of 1e-4 s and the switching instants bisected to rounding.
"""
import sys


def f(x, u):
    s, v, m = x
    return (v, (u - 0.02*v*v)/m, -0.01*u*u)


def rk4(x, u, h):
    k1 = f(x, u); k2 = f([x[i]+h/2*k1[i] for i in range(3)], u)
    k3 = f([x[i]+h/2*k2[i] for i in range(3)], u); k4 = f([x[i]+h*k3[i] for i in range(3)], u)
    return [x[i] + h/6*(k1[i]+2*k2[i]+2*k3[i]+k4[i]) for i in range(3)]


def until(x, u, stop, h=1e-4):
    t = 0.0
    while True:
        y = rk4(x, u, h)
        if stop(y):  # bisect the last step
            lo, hi = 0.0, h
            for _ in range(60):
                mid = (lo+hi)/2
                if stop(rk4(x, u, mid)): hi = mid
                else: lo = mid
            return rk4(x, u, hi), t + hi
        x, t = y, t + h


def total(t2, relaxed):
    x, t1 = until([0.0, 0.0, 1.0], 1.0, lambda y: y[1] >= 1.7)
    s, v, m = x
    rate = 0.01 if relaxed else 0.01*(0.02*1.7*1.7)**2
    x = [s + 1.7*t2, 1.7, m - rate*t2]
    x, t3 = until(x, -1.0, lambda y: y[1] <= 0.0)
    return x[0], t1 + t2 + t3


for relaxed in (False, True):
    lo, hi = 0.0, 6.0
    for _ in range(60):
        mid = (lo+hi)/2
        if total(mid, relaxed)[0] < 10.0: lo = mid
        else: hi = mid
    s, T = total(hi, relaxed)
    print(("relaxed (chattering) cruise" if relaxed else "constant-control cruise"), "T = %.6f" % T, "s_end = %.9f" % s)
