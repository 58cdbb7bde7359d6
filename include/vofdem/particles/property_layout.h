// Named slots in the property array that every particle carries.
#pragma once

#include <deal.II/numerics/data_component_interpretation.h>

#include <string>
#include <vector>

namespace vofdem
{
  /**
   * Modules add their slots (velocity, diameter, force, ...) before the
   * particle handler is initialised; afterwards the layout is fixed and slot
   * indices can be cached for hot loops (look them up once, never per particle).
   */
  class PropertyLayout
  {
  public:
    /** Add a slot of `n_components` doubles; returns the index of its first one. */
    unsigned int
    add(const std::string &name, const unsigned int n_components, const bool is_vector);

    /** Index of the first component of a slot; throws if there is none. */
    unsigned int
    index(const std::string &name) const;

    bool
    has(const std::string &name) const;

    unsigned int
    size() const
    {
      return n_properties;
    }

    /** Names and interpretations per component, for Particles::DataOut. */
    std::vector<std::string>
    component_names() const;

    std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
    component_interpretations() const;

    void
    freeze()
    {
      frozen = true;
    }

  private:
    struct Slot
    {
      std::string  name;
      unsigned int first;
      unsigned int n_components;
      bool         is_vector;
    };
    std::vector<Slot> slots;
    unsigned int      n_properties = 0;
    bool              frozen       = false;
  };
} // namespace vofdem
