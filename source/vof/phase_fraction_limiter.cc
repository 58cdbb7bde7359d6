// One explicit sub-step of the phase fraction: upwind fluxes plus the central and compression
// fluxes limited by Zalesak's FCT limiter (bounded in [0, 1], exactly conservative).

#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;

  /** One explicit sub-step of length dt with the corrected fluxes held fixed. */
  template <int dim, typename Data>
  double
  substep(Data &d, const double dt)
  {
    const unsigned int n_faces = d.faces.size();
    const double       c_alpha = d.compression;
    auto              &a       = d.alpha;

    // Interface normals: Gauss-Green gradients of the cell values.
    if (c_alpha > 0)
      {
        for (const unsigned int k : d.owned_cells)
          d.gradient[k] = Tensor<1, dim>();
        for (const auto &face : d.faces)
          {
            const double         af = face.L == none ? a[face.K] : 0.5 * (a[face.K] + a[face.L]);
            const Tensor<1, dim> v  = (af * face.area) * face.normal;
            if (face.K_owned)
              d.gradient[face.K] += v;
            if (face.L_owned)
              d.gradient[face.L] -= v;
          }
        for (const unsigned int k : d.owned_cells)
          d.gradient[k] /= d.cell_volume[k];
        d.exchange(d.gradient);
      }

    // Low-order (upwind) and antidiffusive (central + compression - upwind) fluxes.
    double outflow = 0;
    for (const unsigned int k : d.owned_cells)
      {
        d.water[k]      = a[k] * d.fluid_volume[k];
        d.new_volume[k] = d.fluid_volume[k];
      }
    for (unsigned int r = 0; r < n_faces; ++r)
      {
        const auto  &face = d.faces[r];
        const double F    = d.corrected[r];
        const double aK   = a[face.K];
        double       lo;
        if (face.L == none)
          {
            lo                 = F * (F >= 0 ? aK : d.alpha_in[r]);
            d.antidiffusive[r] = 0;
            outflow += dt * lo;
          }
        else
          {
            const double aL = a[face.L];
            lo              = F * (F >= 0 ? aK : aL);
            double hi       = 0.5 * F * (aK + aL);
            if (c_alpha > 0)
              {
                const Tensor<1, dim> g    = 0.5 * (d.gradient[face.K] + d.gradient[face.L]);
                const double         norm = g.norm();
                if (norm > 1e-12 * std::sqrt(face.coefficient / face.area))
                  {
                    const double C = c_alpha * std::abs(F) * (g * face.normal) / norm;
                    hi += C > 0 ? C * aK * (1 - aL) : C * aL * (1 - aK);
                  }
              }
            d.antidiffusive[r] = hi - lo;
          }
        if (face.K_owned)
          {
            d.water[face.K] -= dt * lo;
            d.new_volume[face.K] -= dt * F;
          }
        if (face.L_owned)
          {
            d.water[face.L] += dt * lo;
            d.new_volume[face.L] += dt * F;
          }
      }
    for (const unsigned int k : d.owned_cells)
      d.low[k] = d.water[k] / d.new_volume[k];
    d.exchange(d.low);

    // Zalesak's limiter: the antidiffusive fluxes may not take a cell beyond the
    // extrema of itself and its face neighbours, old and low-order values.
    for (const unsigned int k : d.owned_cells)
      {
        d.alpha_max[k] = std::max(a[k], d.low[k]);
        d.alpha_min[k] = std::min(a[k], d.low[k]);
        d.p_plus[k]    = 0;
        d.p_minus[k]   = 0;
      }
    for (unsigned int r = 0; r < n_faces; ++r)
      {
        const auto &face = d.faces[r];
        if (face.L == none)
          continue;
        const double A = dt * d.antidiffusive[r]; // out of K
        if (face.K_owned)
          {
            d.alpha_max[face.K] = std::max({d.alpha_max[face.K], a[face.L], d.low[face.L]});
            d.alpha_min[face.K] = std::min({d.alpha_min[face.K], a[face.L], d.low[face.L]});
            (A > 0 ? d.p_minus[face.K] : d.p_plus[face.K]) += std::abs(A);
          }
        if (face.L_owned)
          {
            d.alpha_max[face.L] = std::max({d.alpha_max[face.L], a[face.K], d.low[face.K]});
            d.alpha_min[face.L] = std::min({d.alpha_min[face.L], a[face.K], d.low[face.K]});
            (A > 0 ? d.p_plus[face.L] : d.p_minus[face.L]) += std::abs(A);
          }
      }
    for (const unsigned int k : d.owned_cells)
      {
        const double top    = std::min(d.alpha_max[k], 1.);
        const double bottom = std::max(d.alpha_min[k], 0.);
        const double W      = d.new_volume[k];
        d.r_plus[k] = d.p_plus[k] > 0 ? std::clamp(W * (top - d.low[k]) / d.p_plus[k], 0., 1.) : 1.;
        d.r_minus[k] =
          d.p_minus[k] > 0 ? std::clamp(W * (d.low[k] - bottom) / d.p_minus[k], 0., 1.) : 1.;
        d.water[k] = d.low[k] * W;
      }
    d.exchange(d.r_plus);
    d.exchange(d.r_minus);
    for (unsigned int r = 0; r < n_faces; ++r)
      {
        const auto &face = d.faces[r];
        if (face.L == none)
          continue;
        const double A      = d.antidiffusive[r];
        const double lambda = A >= 0 ? std::min(d.r_minus[face.K], d.r_plus[face.L]) :
                                       std::min(d.r_plus[face.K], d.r_minus[face.L]);
        if (face.K_owned)
          d.water[face.K] -= dt * lambda * A;
        if (face.L_owned)
          d.water[face.L] += dt * lambda * A;
      }
    for (const unsigned int k : d.owned_cells)
      {
        d.fluid_volume[k] = d.new_volume[k];
        a[k]              = d.water[k] / d.new_volume[k];
      }
    d.exchange(a);
    return outflow;
  }



  template double
  substep<2>(PhaseFraction<2>::Data &, const double);
  template double
  substep<3>(PhaseFraction<3>::Data &, const double);
} // namespace vofdem
