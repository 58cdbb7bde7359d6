#!/usr/bin/env python3
"""Reference of tests/scenes/turbulence_smagorinsky_van_driest.prm: plane Couette flow (lid
speed U over a no-slip bed, gap H, N x N square cells of size Delta = H / N, periodic in x)
with Smagorinsky's nu_t damped by van Driest. The steady flow has one shear stress
tau = (nu + nu_t,i) gamma_i in every row i of cells (rho = 1); nu_t,i is constant per cell, so
the velocity is linear in each cell, which the Q2 velocity holds exactly: the discrete
solution is this cell-wise one. In row i (centre y_i = (i + 1/2) Delta)

  nu_t,i = (C_s Delta (1 - exp(-y_i u_tau / (nu A+))))^2 gamma_i,  u_tau = sqrt(nu gamma_0)

(tau_w = mu du/dy at the bed, from the bed row's gamma_0), with sum_i Delta gamma_i = U. The
fixed point is found by the relaxed iteration of the solver's steady cycles, to round-off.
Prints eddy_viscosity_max (the top row's nu_t), force_x = L tau on the bed (L = H), and the
same without the damping."""
import math


def couette(U, H, N, nu, cs, a_plus, damping=True, iterations=400):
    h = H / N
    y = [(i + 0.5) * h for i in range(N)]
    gamma = [U / H] * N
    nu_t = None
    for _ in range(iterations):
        u_tau = math.sqrt(nu * gamma[0])
        new = [
            (cs * h * ((1 - math.exp(-y[i] * u_tau / (nu * a_plus))) if damping else 1)) ** 2
            * gamma[i]
            for i in range(N)
        ]
        nu_t = new if nu_t is None else [0.5 * (a + b) for a, b in zip(nu_t, new)]
        tau = U / sum(h / (nu + n) for n in nu_t)
        gamma = [tau / (nu + n) for n in nu_t]
    return nu_t, gamma, tau, math.sqrt(nu * gamma[0])


if __name__ == "__main__":
    U, H, N, nu, cs, a_plus = 10.0, 0.1, 8, 1e-3, 0.17, 26.0
    nu_t, gamma, tau, u_tau = couette(U, H, N, nu, cs, a_plus)
    print("van Driest: eddy_viscosity_max = %.16e, force_x = %.16e" % (max(nu_t), H * tau))
    print("  u_tau = %.10g m/s, y+ of the rows:" % u_tau,
          " ".join("%.4g" % ((i + 0.5) * H / N * u_tau / nu) for i in range(N)))
    print("  nu_t of the rows:", " ".join("%.6e" % n for n in nu_t))
    nu_t, gamma, tau, u_tau = couette(U, H, N, nu, cs, a_plus, damping=False)
    print("undamped:   eddy_viscosity_max = %.16e, force_x = %.16e" % (max(nu_t), H * tau))
