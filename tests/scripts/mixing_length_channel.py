#!/usr/bin/env python3
"""Reference of tests/scenes/turbulence_mixing_length.prm: the steady open channel of depth h
with Prandtl's mixing length l = kappa (y + y0) sqrt(1 - y / h) over a no-slip bed, driven by
f = rho u*^2 / h. The shear stress is u*^2 (1 - y / h) = (nu + l^2 |u'|) u', so
u' = (-nu + sqrt(nu^2 + 4 l^2 u*^2 (1 - y/h))) / (2 l^2), integrated by Simpson steps.
Prints the lid velocity and the flow rate per unit width (the test's reference values); with
nu = 0 the profile is the log law u = u*/kappa ln(1 + y / y0) (printed for comparison)."""
import math


def channel(h, ustar, y0, nu, kappa=0.41, n=200000):
    dy = h / n
    u = 0.0
    q = 0.0

    def du(y):
        l2 = (kappa * (y + y0)) ** 2 * (1 - y / h)
        r = ustar ** 2 * (1 - y / h)
        return (-nu + math.sqrt(nu * nu + 4 * l2 * r)) / (2 * l2) if l2 > 0 else r / nu

    for i in range(n):
        y = i * dy
        un = u + dy * (du(y) + 4 * du(y + dy / 2) + du(y + dy)) / 6
        q += dy * (u + un) / 2
        u = un
    return u, q


if __name__ == "__main__":
    h, ustar, y0, nu = 0.05, 0.03, 1e-3, 1e-6
    us, q = channel(h, ustar, y0, nu)
    print("u_lid %.10g  flow_rate %.10g  U_b %.10g" % (us, q, q / h))
    print("log law (nu = 0): u_lid %.10g" % (ustar / 0.41 * math.log(1 + h / y0)))
