// Zanke's bed turbulence at the grains (seed eqs. 8-10) for `subsection Coupling`: the
// random n of each grain and fluctuation interval, u'_rms/u*, and the fluctuated drag
// `Drag fluctuation = zanke`; the `zanke` lift (eq. 13) reads the same n and u'_rms/u*.
#pragma once

#include <deal.II/base/tensor.h>

#include <cstdint>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace vofdem
{
  template <int dim>
  struct FluidAtGrains;

  template <int dim>
  class ZankeTurbulence
  {
  public:
    /** `Drag fluctuation` in `subsection Coupling` and `subsection Zanke turbulence`. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Inside `subsection Coupling`. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** `Drag fluctuation = zanke`. */
    bool
    fluctuates_drag() const
    {
      return fluctuate_drag_;
    }

    /** The index of the draw of n at the forces' time: the fluid step with `Fluctuation
        interval = 0`, else floor(t / interval). */
    std::uint64_t
    draw(const FluidAtGrains<dim> &fluid) const;

    /**
     * For the n grains of a batch: n (random_normal), u'_rms/u* (rms_ratio) and u'_rms/u_r
     * (intensity), from u_r = |u_f - u_p|, d, nu = mu/rho and the grain's id; 0 (and no
     * work) where bed_surface is 0.
     */
    void
    fill(const FluidAtGrains<dim>     &fluid,
         const unsigned int            n,
         const std::uint64_t          *id,
         const double                 *diameter,
         const dealii::Tensor<1, dim> *velocity,
         const dealii::Tensor<1, dim> *fluid_velocity,
         const double                 *density,
         const double                 *viscosity,
         const double                 *bed_surface,
         double                       *random_normal,
         double                       *rms_ratio,
         double                       *intensity) const;

    /** Eq. 8: gamma and F_D of each grain times (1 + n u'_rms/u_r)^2 where bed_surface is 1. */
    void
    fluctuate(const unsigned int      n,
              const double           *random_normal,
              const double           *intensity,
              const double           *bed_surface,
              double                 *drag_coefficient,
              dealii::Tensor<1, dim> *force) const;

    double
    depth_ratio() const
    {
      return h_over_d;
    }

  private:
    bool          fluctuate_drag_ = false;
    double        h_over_d        = 100;
    double        interval        = 0;
    std::uint64_t seed            = 1;
  };
} // namespace vofdem
