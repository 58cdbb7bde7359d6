// Flagging cells for refinement from the registered indicators, within level limits.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/lac/vector.h>

#include <vofdem/adaptivity/adaptivity.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  Adaptivity<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Adaptivity");
    prm.declare_entry("Frequency",
                      "0",
                      Patterns::Integer(0),
                      "Adapt the mesh every this many steps (0: never).");
    prm.declare_entry("Initial cycles",
                      "0",
                      Patterns::Integer(0, 20),
                      "Adaptation cycles on the initial state before the first step.");
    prm.declare_entry("Minimum level",
                      "0",
                      Patterns::Integer(0, 30),
                      "No cell is coarsened below this refinement level.");
    prm.declare_entry("Maximum level",
                      "10",
                      Patterns::Integer(0, 30),
                      "No cell is refined beyond this refinement level.");
    prm.declare_entry("Strategy",
                      "fixed number",
                      Patterns::Selection("fixed number|fixed fraction|threshold"),
                      "`fixed number`: refine/coarsen the given fractions of the "
                      "cells. `fixed fraction`: the cells holding those fractions "
                      "of the total indicator. `threshold`: refine where the "
                      "combined indicator exceeds `Refine threshold`, coarsen "
                      "where it is below `Coarsen threshold` (indicators are "
                      "normalised to a maximum of 1).");
    prm.declare_entry("Refine fraction", "0.3", Patterns::Double(0., 1.), "See `Strategy`.");
    prm.declare_entry("Coarsen fraction", "0.1", Patterns::Double(0., 1.), "See `Strategy`.");
    prm.declare_entry("Refine threshold", "0.5", Patterns::Double(0.), "See `Strategy`.");
    prm.declare_entry("Coarsen threshold", "0.1", Patterns::Double(0.), "See `Strategy`.");
    prm.declare_entry("Indicators",
                      "",
                      Patterns::MultipleSelection(
                        RefinementIndicatorRegistry<dim>::instance().pattern()),
                      "Comma-separated refinement indicators, each normalised to a "
                      "maximum of 1 and summed. " +
                        RefinementIndicatorRegistry<dim>::instance().documentation());
    RefinementIndicatorRegistry<dim>::instance().declare_all_parameters(prm);
    prm.leave_subsection();
  }



  template <int dim>
  void
  Adaptivity<dim>::parse_parameters(ParameterHandler &prm, const unsigned int initial_level)
  {
    prm.enter_subsection("Adaptivity");
    frequency         = prm.get_integer("Frequency");
    n_initial_cycles  = prm.get_integer("Initial cycles");
    min_level         = prm.get_integer("Minimum level");
    max_level         = prm.get_integer("Maximum level");
    strategy          = prm.get("Strategy");
    refine_fraction   = prm.get_double("Refine fraction");
    coarsen_fraction  = prm.get_double("Coarsen fraction");
    refine_threshold  = prm.get_double("Refine threshold");
    coarsen_threshold = prm.get_double("Coarsen threshold");
    const auto names  = split_and_trim(prm.get("Indicators"), ',');
    indicators.clear();
    for (const auto &name : names)
      {
        indicators.push_back(
          RefinementIndicatorRegistry<dim>::instance().create(name, "Indicators"));
        indicators.back()->parse_parameters(prm);
      }
    prm.leave_subsection();

    if (n_initial_cycles > 0 && frequency == 0)
      frequency = std::numeric_limits<unsigned int>::max();
    if (enabled())
      {
        check_input(!indicators.empty(),
                    "`subsection Adaptivity` is on (`Frequency` or `Initial cycles` > 0) but "
                    "`Indicators` is empty; name at least one indicator.");
        check_input(min_level <= max_level,
                    "`Minimum level` (" + std::to_string(min_level) +
                      ") exceeds `Maximum level` (" + std::to_string(max_level) +
                      ") in `subsection Adaptivity`.");
        check_input(initial_level >= min_level && initial_level <= max_level,
                    "`Initial global refinement` in `subsection Mesh` (" +
                      std::to_string(initial_level) +
                      ") must lie between `Minimum level` and `Maximum level` of "
                      "`subsection Adaptivity`.");
        check_input(strategy != "threshold" || coarsen_threshold <= refine_threshold,
                    "`Coarsen threshold` exceeds `Refine threshold` in `subsection Adaptivity`.");
      }
  }



  template <int dim>
  bool
  Adaptivity<dim>::flag_cells(const SimulationContext<dim> &context) const
  {
    auto &tria = context.triangulation;

    Vector<float> combined(tria.n_active_cells());
    Vector<float> single(tria.n_active_cells());
    for (const auto &indicator : indicators)
      {
        single = 0;
        indicator->compute(context, single);
        float local_max = 0;
        for (const auto &cell : tria.active_cell_iterators())
          if (cell->is_locally_owned())
            local_max = std::max(local_max, single[cell->active_cell_index()]);
        const float global_max = Utilities::MPI::max(local_max, context.mpi_communicator);
        if (global_max > 0)
          combined.add(1.f / global_max, single);
      }

    if (strategy == "fixed number")
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(tria,
                                                                             combined,
                                                                             refine_fraction,
                                                                             coarsen_fraction);
    else if (strategy == "fixed fraction")
      parallel::distributed::GridRefinement::refine_and_coarsen_fixed_fraction(tria,
                                                                               combined,
                                                                               refine_fraction,
                                                                               coarsen_fraction);
    else
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const float value = combined[cell->active_cell_index()];
            if (value > refine_threshold)
              cell->set_refine_flag();
            else if (value < coarsen_threshold)
              cell->set_coarsen_flag();
          }

    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          if (cell->level() >= static_cast<int>(max_level))
            cell->clear_refine_flag();
          if (cell->level() <= static_cast<int>(min_level))
            cell->clear_coarsen_flag();
        }

    // No prepare_coarsening_and_refinement() here: execute does it, after
    // exchanging the flags of ghost cells.
    unsigned int flagged = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && (cell->refine_flag_set() || cell->coarsen_flag_set()))
        ++flagged;
    return Utilities::MPI::sum(flagged, context.mpi_communicator) > 0;
  }

  template class Adaptivity<2>;
  template class Adaptivity<3>;
} // namespace vofdem
