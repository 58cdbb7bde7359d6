// The `particle count` refinement indicator: number of particles in the cell.
#include <deal.II/distributed/tria.h>

#include <deal.II/lac/vector.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/input_error.h>
#include <vofdem/particles/particle_system.h>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  class ParticleCountIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(ParameterHandler &)
    {}

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<ParticleSystem<dim>>() != nullptr,
                  "The `particle count` indicator in `subsection Adaptivity` needs "
                  "`Enabled = true` in `subsection Particles`.");
    }

    void
    compute(const SimulationContext<dim> &context, Vector<float> &indicator) const override
    {
      const auto &handler = context.template find<ParticleSystem<dim>>()->handler();
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          indicator[cell->active_cell_index()] = handler.n_particles_in_cell(cell);
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::ParticleCountIndicator,
                      "particle count",
                      "The number of particles in the cell: refines where the particles are.")
