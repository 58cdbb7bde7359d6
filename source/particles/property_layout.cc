// Named particle property slots.
#include <vofdem/core/input_error.h>
#include <vofdem/particles/property_layout.h>

namespace vofdem
{
  unsigned int
  PropertyLayout::add(const std::string &name,
                      const unsigned int n_components,
                      const bool         is_vector)
  {
    if (frozen)
      throw RunError("particle property slot '" + name +
                     "' added after the particle handler was initialised (a bug)");
    if (has(name))
      throw RunError("particle property slot '" + name + "' added twice (a bug)");
    slots.push_back({name, n_properties, n_components, is_vector});
    n_properties += n_components;
    return slots.back().first;
  }



  bool
  PropertyLayout::has(const std::string &name) const
  {
    for (const auto &slot : slots)
      if (slot.name == name)
        return true;
    return false;
  }



  unsigned int
  PropertyLayout::index(const std::string &name) const
  {
    for (const auto &slot : slots)
      if (slot.name == name)
        return slot.first;
    throw RunError("no particle property slot named '" + name + "' (a bug)");
  }



  std::vector<std::string>
  PropertyLayout::component_names() const
  {
    std::vector<std::string> names;
    for (const auto &slot : slots)
      for (unsigned int c = 0; c < slot.n_components; ++c)
        names.push_back(slot.name);
    return names;
  }



  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
  PropertyLayout::component_interpretations() const
  {
    using namespace dealii::DataComponentInterpretation;
    std::vector<DataComponentInterpretation> result;
    for (const auto &slot : slots)
      for (unsigned int c = 0; c < slot.n_components; ++c)
        result.push_back(slot.is_vector ? component_is_part_of_vector : component_is_scalar);
    return result;
  }
} // namespace vofdem
