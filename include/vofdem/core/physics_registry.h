// The registry of the physics a scene can switch on: each physics adds itself from its own file.
#pragma once

#include <vofdem/core/physics.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace vofdem
{
  /**
   * What Simulation<dim> needs to know of a physics it does not include: how to declare
   * its subsection (and its entries of a `Boundary conditions` subsection), whether the
   * scene switches it on, and how to build it. `order` is the order of construction and
   * of the lifecycle hooks other than advance() (a physics is built after the physics it
   * uses, and statistics columns come in this order); the order of the coupled step is
   * Stage's, not this one.
   */
  template <int dim>
  struct PhysicsEntry
  {
    std::string                                     name;
    unsigned int                                    order;
    std::function<void(dealii::ParameterHandler &)> declare_parameters;
    /** Declares the entries inside one `subsection Boundary conditions / <name>`; may be
        empty. */
    std::function<void(dealii::ParameterHandler &)> declare_boundary_parameters;
    std::function<bool(dealii::ParameterHandler &)> enabled;
    /** Can it take part in `Method = steady` (a static constexpr bool has_steady_state =
        true of the class)? */
    bool has_steady_state = false;
    std::function<std::unique_ptr<Physics<dim>>(const SimulationContext<dim> &,
                                                dealii::ParameterHandler &)>
      create;
  };

  template <int dim>
  class PhysicsRegistry
  {
  public:
    static PhysicsRegistry &
    instance();

    /** Aborts on a second physics of the same name or order (a programming error). */
    bool
    add(PhysicsEntry<dim> entry);

    /** In `order`. */
    const std::vector<PhysicsEntry<dim>> &
    entries() const
    {
      return list;
    }

  private:
    std::vector<PhysicsEntry<dim>> list;
  };

  namespace internal
  {
    template <typename T, typename = void>
    struct HasBoundaryParameters : std::false_type
    {};
    template <typename T>
    struct HasBoundaryParameters<T,
                                 std::void_t<decltype(T::declare_boundary_parameters(
                                   std::declval<dealii::ParameterHandler &>()))>> : std::true_type
    {};

    template <typename T, typename = void>
    struct HasSteadyState : std::false_type
    {};
    template <typename T>
    struct HasSteadyState<T, std::enable_if_t<T::has_steady_state>> : std::true_type
    {};

    template <typename T, int dim, typename = void>
    struct HasCreate : std::false_type
    {};
    template <typename T, int dim>
    struct HasCreate<T,
                     dim,
                     std::void_t<decltype(T::create(std::declval<const SimulationContext<dim> &>(),
                                                    std::declval<dealii::ParameterHandler &>()))>>
        : std::true_type
    {};

    /** The entry of `Model<dim>`: its static declare_parameters(prm) and enabled(prm);
        its static create(context, prm) if it has one, else its constructor from the
        context followed by parse_parameters(prm); and its static
        declare_boundary_parameters(prm) if it has one. */
    template <template <int> class Model, int dim>
    PhysicsEntry<dim>
    physics_entry(const std::string &name, const unsigned int order)
    {
      PhysicsEntry<dim> entry;
      entry.name               = name;
      entry.order              = order;
      entry.declare_parameters = [](dealii::ParameterHandler &prm) {
        Model<dim>::declare_parameters(prm);
      };
      if constexpr (HasBoundaryParameters<Model<dim>>::value)
        entry.declare_boundary_parameters = [](dealii::ParameterHandler &prm) {
          Model<dim>::declare_boundary_parameters(prm);
        };
      entry.enabled = [](dealii::ParameterHandler &prm) {
        return Model<dim>::enabled(prm);
      };
      entry.has_steady_state = HasSteadyState<Model<dim>>::value;
      entry.create = [](const SimulationContext<dim> &context, dealii::ParameterHandler &prm) {
        if constexpr (HasCreate<Model<dim>, dim>::value)
          return std::unique_ptr<Physics<dim>>(Model<dim>::create(context, prm));
        else
          {
            auto physics = std::make_unique<Model<dim>>(context);
            physics->parse_parameters(prm);
            return std::unique_ptr<Physics<dim>>(std::move(physics));
          }
      };
      return entry;
    }
  } // namespace internal
} // namespace vofdem

#define VOFDEM_PHYSICS_CONCAT_(a, b) a##b
#define VOFDEM_PHYSICS_CONCAT(a, b) VOFDEM_PHYSICS_CONCAT_(a, b)

/**
 * Register the physics class template `Model<dim>` for dim = 2 and 3 under `name`, built
 * in position `order` (see PhysicsEntry). Use it once, in the physics' own .cc file.
 */
#define VOFDEM_REGISTER_PHYSICS(Model, name, order)                          \
  namespace                                                                  \
  {                                                                          \
    const bool VOFDEM_PHYSICS_CONCAT(vofdem_physics_registered_, __LINE__) = \
      ::vofdem::PhysicsRegistry<2>::instance().add(                          \
        ::vofdem::internal::physics_entry<Model, 2>(name, order)) &&         \
      ::vofdem::PhysicsRegistry<3>::instance().add(                          \
        ::vofdem::internal::physics_entry<Model, 3>(name, order));           \
  }
