// Zanke's drag fluctuation (seed eqs. 8-10): `Drag fluctuation = zanke` and `subsection
// Zanke turbulence` of `subsection Coupling`; the pure functions are in coupling/zanke.h.
#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/input_error.h>
#include <vofdem/coupling/grain_force.h>
#include <vofdem/coupling/zanke.h>
#include <vofdem/coupling/zanke_turbulence.h>

#include <cmath>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  ZankeTurbulence<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Drag fluctuation",
                      "none",
                      Patterns::Selection("none|zanke"),
                      "`zanke`: the drag of each grain at the bed surface is F_D = (1 + n "
                      "u'_rms/u_r)^2 F_D,mean (seed eq. 8) with u_r = |u_f - u_p|, u* from "
                      "Zanke's velocity law at y = k_s = d (eq. 9), u'_rms/u* from eq. 10 "
                      "and n ~ N(0, 1) of `subsection Zanke turbulence`; the fluid feels "
                      "the same fluctuated drag (its gamma is scaled). `none`: the mean drag.");
    prm.enter_subsection("Zanke turbulence");
    prm.declare_entry("Depth to diameter ratio",
                      "100",
                      Patterns::Double(),
                      "h/d of eq. 10 (> 1): the flow depth over the grain diameter (the seed "
                      "takes about 100).");
    prm.declare_entry("Fluctuation interval",
                      "0",
                      Patterns::Double(0.),
                      "How long one draw of n holds (s): 0 draws anew every fluid time step "
                      "(the forces are updated once a fluid step); T > 0 draws at t = k T.");
    prm.declare_entry("Seed",
                      "1",
                      Patterns::Integer(0),
                      "The scene's seed of the random numbers n: n depends on the seed, the "
                      "grain's id and the draw only (not on the ranks or a restart).");
    prm.leave_subsection();
  }



  template <int dim>
  void
  ZankeTurbulence<dim>::parse_parameters(ParameterHandler &prm)
  {
    fluctuate_drag_ = prm.get("Drag fluctuation") == "zanke";
    prm.enter_subsection("Zanke turbulence");
    h_over_d = prm.get_double("Depth to diameter ratio");
    interval = prm.get_double("Fluctuation interval");
    seed     = prm.get_integer("Seed");
    prm.leave_subsection();
    check_input(h_over_d > 1,
                "`Depth to diameter ratio` (h/d of eq. 10) in `subsection Coupling / "
                "subsection Zanke turbulence` must be larger than 1 (it is " +
                  std::to_string(h_over_d) + "): the flow depth over the grain diameter.");
  }



  template <int dim>
  std::uint64_t
  ZankeTurbulence<dim>::draw(const FluidAtGrains<dim> &fluid) const
  {
    if (interval <= 0)
      return fluid.step;
    return static_cast<std::uint64_t>(std::floor(fluid.time / interval));
  }



  template <int dim>
  void
  ZankeTurbulence<dim>::fill(const FluidAtGrains<dim> &fluid,
                             const unsigned int        n,
                             const std::uint64_t      *id,
                             const double             *diameter,
                             const Tensor<1, dim>     *velocity,
                             const Tensor<1, dim>     *fluid_velocity,
                             const double             *density,
                             const double             *viscosity,
                             const double             *bed_surface,
                             double                   *random_normal,
                             double                   *rms_ratio,
                             double                   *intensity) const
  {
    const std::uint64_t k = draw(fluid);
    // nu of the constant fluid, or of the mixture at each grain (three phases)
    const double nu_fluid = density == nullptr ? fluid.viscosity / fluid.density : 0.;
    for (unsigned int j = 0; j < n; ++j)
      {
        if (bed_surface[j] == 0)
          {
            random_normal[j] = rms_ratio[j] = intensity[j] = 0;
            continue;
          }
        random_normal[j] = CounterRandom::normal(seed, id[j], k);
        const double nu  = density == nullptr ? nu_fluid : viscosity[j] / density[j];
        const auto   t =
          Zanke::turbulence((fluid_velocity[j] - velocity[j]).norm(), diameter[j], nu, h_over_d);
        rms_ratio[j] = t.rms_ratio;
        intensity[j] = t.intensity;
      }
  }



  template <int dim>
  void
  ZankeTurbulence<dim>::fluctuate(const unsigned int n,
                                  const double      *random_normal,
                                  const double      *intensity,
                                  const double      *bed_surface,
                                  double            *drag_coefficient,
                                  Tensor<1, dim>    *force) const
  {
    for (unsigned int j = 0; j < n; ++j)
      if (bed_surface[j] > 0)
        {
          // eq. 8 scales F_D along u_f - u_p: the same factor on gamma keeps the implicit
          // exchange K_pf of the fluid equal to minus the fluctuated drag
          const double factor = Zanke::drag_factor(random_normal[j], intensity[j]);
          drag_coefficient[j] *= factor;
          force[j] *= factor;
        }
  }

  template class ZankeTurbulence<2>;
  template class ZankeTurbulence<3>;
} // namespace vofdem
