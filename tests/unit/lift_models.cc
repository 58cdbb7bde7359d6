// The lift models of source/coupling/forces/ on a hand-made batch of three grains (3D),
// created by name from their registries as the coupling does: `chepil` (seed eq. 12),
// `zanke` (eq. 13) with the n and u'_rms/u* of include/vofdem/coupling/zanke.h, and
// `saffman-mei`; each force against the formula evaluated here by hand, to 1e-14 relative
// (|F_D| of the bed lifts from the relative velocity along the bed, normal to e).
// Grain 0 lies on a bed (grad alpha_f along +z), grain 1 inside a uniform bed (the direction
// falls back to -g/|g|), grain 2 is not at the bed surface (no bed lift).
#include <deal.II/base/parameter_handler.h>

#include <vofdem/coupling/grain_force.h>
#include <vofdem/coupling/zanke.h>
#include <vofdem/coupling/zanke_turbulence.h>

#include <cmath>
#include <cstdio>

using namespace vofdem;
using dealii::Tensor;

namespace
{
  bool ok = true;

  void
  check(const char *what, const Tensor<1, 3> &got, const Tensor<1, 3> &expected)
  {
    const double error = (got - expected).norm() / std::max(expected.norm(), 1e-300);
    const bool   good  = expected.norm() == 0 ? got.norm() == 0 : error <= 1e-14;
    std::printf("%-34s %.10e %.10e %.10e  error %.0e %s\n",
                what,
                got[0],
                got[1],
                got[2],
                error,
                good ? "ok" : "FAILED");
    ok = ok && good;
  }
} // namespace

int
main()
{
  dealii::ParameterHandler prm;
  prm.enter_subsection("Coupling");
  ZankeTurbulence<3>::declare_parameters(prm); // (also links the library, whose models register)
  LiftModelRegistry<3>::instance().declare_all_parameters(prm);
  GrainForceRegistry<3>::instance().declare_all_parameters(prm);
  prm.leave_subsection();
  prm.parse_input_from_string("subsection Coupling\n subsection Zanke lift\n  set Prefactor = "
                              "0.4\n end\nend\n");

  FluidAtGrains<3> fluid;
  fluid.density   = 998.2;
  fluid.viscosity = 1e-3;
  fluid.gravity   = Tensor<1, 3>({0, 0, -9.81});

  const unsigned int n    = 3;
  double             d[n] = {2e-3, 2e-3, 1e-3}, V[n], eps[n] = {0.6, 0.45, 0.9},
         gamma[n] = {2e-4, 1.5e-4, 1e-4}, rn[n], rms[n], surface[n] = {1, 1, 0};
  Tensor<1, 3> up[n], uf[n], grad_alpha[n], force[n];
  Tensor<2, 3> grad_u[n];
  double      *props[n] = {nullptr, nullptr, nullptr};
  uf[0]                 = Tensor<1, 3>({0.29, 0.01, 0});
  uf[1]                 = Tensor<1, 3>({0.01, 0, 0.0004});
  uf[2]                 = Tensor<1, 3>({0.4, 0, 0});
  up[2]                 = Tensor<1, 3>({0.1, 0, 0.01});
  grad_alpha[0]         = Tensor<1, 3>({10, 0, 200});  // |grad| d = 0.4: a direction
  grad_alpha[1]         = Tensor<1, 3>({0.1, 0, 0.2}); // |grad| d = 4.5e-4: the fallback
  grad_alpha[2]         = Tensor<1, 3>({0, 0, 50});
  grad_u[0][0][2]       = 30; // du/dz
  grad_u[1][0][2]       = 5;
  grad_u[2][0][2]       = 100;
  grad_u[2][1][0]       = -20; // dv/dx
  for (unsigned int k = 0; k < n; ++k)
    {
      V[k] = M_PI * d[k] * d[k] * d[k] / 6;
      const auto t =
        Zanke::turbulence((uf[k] - up[k]).norm(), d[k], fluid.viscosity / fluid.density, 100);
      rn[k]  = CounterRandom::normal(1, 40 + k, 3);
      rms[k] = t.rms_ratio;
    }
  GrainBatch<3> b;
  b.n                       = n;
  b.diameter                = d;
  b.volume                  = V;
  b.void_fraction           = eps;
  b.velocity                = up;
  b.fluid_velocity          = uf;
  b.fluid_fraction_gradient = grad_alpha;
  b.velocity_gradient       = grad_u;
  b.random_normal           = rn;
  b.rms_ratio               = rms;
  b.bed_surface             = surface;
  b.properties              = props;
  b.drag_coefficient        = gamma;
  b.force                   = force;

  prm.enter_subsection("Coupling");
  auto chepil = LiftModelRegistry<3>::instance().create("chepil", "Lift model");
  auto zanke  = LiftModelRegistry<3>::instance().create("zanke", "Lift model");
  auto mei    = GrainForceRegistry<3>::instance().create("saffman-mei", "Forces");
  chepil->parse_parameters(prm);
  zanke->parse_parameters(prm);
  mei->parse_parameters(prm);
  prm.leave_subsection();

  const Tensor<1, 3> e0 = grad_alpha[0] / grad_alpha[0].norm(), e1({0, 0, 1});
  // |F_D| of the lifts: the drag of the relative velocity along the bed (normal to e)
  const auto along_bed = [](const Tensor<1, 3> &u, const Tensor<1, 3> &e) {
    return (u - (u * e) * e).norm();
  };
  const double D0 = gamma[0] * along_bed(uf[0] - up[0], e0),
               D1 = gamma[1] * along_bed(uf[1] - up[1], e1);
  char name[64];

  chepil->compute(fluid, b);
  check("chepil, grain on the bed", force[0], 0.85 * D0 * e0);
  check("chepil, grain in a uniform bed", force[1], 0.85 * D1 * e1);
  check("chepil, grain off the surface", force[2], Tensor<1, 3>());
  {
    // grain 0 moving along e relative to the fluid (lifted off): no lift from that motion
    const Tensor<1, 3> saved = up[0];
    up[0]                    = uf[0] + 0.5 * e0;
    chepil->compute(fluid, b);
    // (round-off of uf + 0.5 e - uf: at most 1e-15 of the drag 0.5 gamma of that motion)
    const bool good = force[0].norm() <= 1e-15 * 0.5 * gamma[0];
    std::printf("%-34s |F_L| below 1e-15 of the drag of that motion %s\n",
                "chepil, grain moving along e",
                good ? "ok" : "FAILED");
    ok    = ok && good;
    up[0] = saved;
  }

  zanke->compute(fluid, b);
  std::printf("zanke: n = %.10f, %.10f; u'_rms/u* = %.10f, %.10f\n", rn[0], rn[1], rms[0], rms[1]);
  check("zanke, grain on the bed", force[0], 0.4 * std::pow(rn[0] * rms[0], 2) * D0 * e0);
  check("zanke, grain in a uniform bed", force[1], 0.4 * std::pow(rn[1] * rms[1], 2) * D1 * e1);
  check("zanke, grain off the surface", force[2], Tensor<1, 3>());

  mei->compute(fluid, b);
  for (unsigned int k = 0; k < n; ++k)
    {
      // omega = curl u: (dw/dy - dv/dz, du/dz - dw/dx, dv/dx - du/dy)
      const Tensor<1, 3> w({grad_u[k][2][1] - grad_u[k][1][2],
                            grad_u[k][0][2] - grad_u[k][2][0],
                            grad_u[k][1][0] - grad_u[k][0][1]});
      const Tensor<1, 3> ur   = uf[k] - up[k];
      const double       rep  = fluid.density * d[k] * ur.norm() / fluid.viscosity;
      const double       res  = fluid.density * d[k] * d[k] * w.norm() / fluid.viscosity;
      const double       beta = res / (2 * rep);
      const double       c    = rep <= 40 ? (1 - 0.3314 * std::sqrt(beta)) * std::exp(-rep / 10) +
                                     0.3314 * std::sqrt(beta) :
                                            0.0524 * std::sqrt(beta * rep);
      // Saffman: 6.46 mu a^2 |u_r| (|omega| / nu)^(1/2), along u_r x omega / |u_r x omega|
      const double a    = d[k] / 2;
      const double saff = 6.46 * fluid.viscosity * a * a * ur.norm() *
                          std::sqrt(w.norm() * fluid.density / fluid.viscosity);
      const Tensor<1, 3> dir = cross_product_3d(ur, w) / (ur.norm() * w.norm());
      std::snprintf(name, sizeof(name), "saffman-mei, grain %u (Re_p %.0f)", k, rep);
      check(name, force[k], c * saff * dir);
    }
  return ok ? 0 : 1;
}
