// A registry of interchangeable models chosen by name in the prm, ASPECT-style.
#pragma once

#include <vofdem/core/input_error.h>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace vofdem
{
  /**
   * One registry per model interface (and per dimension for templated
   * interfaces). Models add themselves from their own .cc file with
   * VOFDEM_REGISTER_MODEL, so a new model is one new file. The names and
   * descriptions become the documentation of the selecting parameter.
   */
  template <typename Interface>
  class Registry
  {
  public:
    struct Entry
    {
      std::string                                     name;
      std::string                                     description;
      std::function<std::unique_ptr<Interface>()>     create;
      std::function<void(dealii::ParameterHandler &)> declare_parameters;
    };

    static Registry &
    instance()
    {
      static Registry registry;
      return registry;
    }

    bool
    add(Entry entry)
    {
      const std::string name = entry.name;
      if (!entries.emplace(name, std::move(entry)).second)
        {
          // Two models with one name: a programming error, found at start-up.
          std::cerr << "vofdem: two models are registered as '" << name << "'" << std::endl;
          std::abort();
        }
      return true;
    }

    /** Names separated by '|' for a Patterns::Selection or MultipleSelection. */
    std::string
    pattern() const
    {
      std::string result;
      for (const auto &e : entries)
        result += (result.empty() ? "" : "|") + e.first;
      return result;
    }

    /** "`name`: description" paragraphs for the parameter documentation. */
    std::string
    documentation() const
    {
      std::string result;
      for (const auto &e : entries)
        result += "`" + e.first + "`: " + e.second.description + " ";
      return result;
    }

    std::vector<std::string>
    names() const
    {
      std::vector<std::string> result;
      for (const auto &e : entries)
        result.push_back(e.first);
      return result;
    }

    void
    declare_all_parameters(dealii::ParameterHandler &prm) const
    {
      for (const auto &e : entries)
        if (e.second.declare_parameters)
          e.second.declare_parameters(prm);
    }

    std::unique_ptr<Interface>
    create(const std::string &name, const std::string &parameter) const
    {
      const auto it = entries.find(name);
      check_input(it != entries.end(),
                  "Unknown model '" + name + "' in '" + parameter + "'; allowed: " + pattern());
      return it->second.create();
    }

  private:
    std::map<std::string, Entry> entries;
  };
} // namespace vofdem

#define VOFDEM_REGISTRY_CONCAT_(a, b) a##b
#define VOFDEM_REGISTRY_CONCAT(a, b) VOFDEM_REGISTRY_CONCAT_(a, b)

/**
 * Register the class template `Model<dim>`, derived from `Interface<dim>`,
 * for dim = 2 and 3 under `name`. `Model<dim>::declare_parameters(prm)` must
 * exist (static); the registry of the scene's dimension calls it.
 */
#define VOFDEM_REGISTER_MODEL(Interface, Model, name, description)                             \
  namespace                                                                                    \
  {                                                                                            \
    const bool VOFDEM_REGISTRY_CONCAT(vofdem_registered_, __LINE__) =                          \
      ::vofdem::Registry<Interface<2>>::instance().add({name,                                  \
                                                        description,                           \
                                                        [] {                                   \
                                                          return std::make_unique<Model<2>>(); \
                                                        },                                     \
                                                        [](dealii::ParameterHandler &prm) {    \
                                                          Model<2>::declare_parameters(prm);   \
                                                        }}) &&                                 \
      ::vofdem::Registry<Interface<3>>::instance().add({name,                                  \
                                                        description,                           \
                                                        [] {                                   \
                                                          return std::make_unique<Model<3>>(); \
                                                        },                                     \
                                                        [](dealii::ParameterHandler &prm) {    \
                                                          Model<3>::declare_parameters(prm);   \
                                                        }});                                   \
  }
