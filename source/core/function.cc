// Parsed functions with a clear error for bad expressions.
#include <deal.II/lac/vector.h>

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>

#include <cmath>
#include <map>

namespace vofdem
{
  using dealii::ParameterHandler;

  void
  declare_function(dealii::ParameterHandler &prm,
                   const std::string        &default_expression,
                   const std::string        &documentation)
  {
    prm.declare_entry("Function expression",
                      default_expression,
                      dealii::Patterns::Anything(),
                      documentation + " Variables x, y (, z) and t; components separated by ';'.");
    prm.declare_entry("Function constants",
                      "",
                      dealii::Patterns::Anything(),
                      "Constants for the expression, e.g. `U=0.3, H=0.41`; pi is predefined.");
  }



  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(dealii::ParameterHandler &prm,
                 const unsigned int        n_components,
                 const std::string        &where)
  {
    const std::string             expression = prm.get("Function expression");
    std::map<std::string, double> constants{{"pi", M_PI}};
    for (const auto &item : split_and_trim(prm.get("Function constants"), ','))
      {
        const auto eq = item.find('=');
        check_input(eq != std::string::npos,
                    "`Function constants` in `" + where + "`: '" + item +
                      "' is not of the form `name=value`.");
        try
          {
            constants[trim(item.substr(0, eq))] = std::stod(item.substr(eq + 1));
          }
        catch (...)
          {
            throw InputError("`Function constants` in `" + where + "`: '" + item +
                             "' has no numeric value.");
          }
      }
    const auto components = split_and_trim(expression, ';');
    check_input(components.size() == n_components,
                "`Function expression` in `" + where + "` has " +
                  std::to_string(components.size()) + " components separated by ';', but " +
                  std::to_string(n_components) + " are needed.");

    const std::string variables = dim == 2 ? "x,y,t" : "x,y,z,t";
    auto              function  = std::make_unique<dealii::FunctionParser<dim>>(n_components);
    try
      {
        function->initialize(variables, components, constants, true);
        // muparser compiles lazily: evaluate once so that a syntax error shows now.
        dealii::Vector<double> values(n_components);
        function->vector_value(dealii::Point<dim>(), values);
      }
    catch (const std::exception &e)
      {
        throw InputError("`Function expression` in `" + where + "` cannot be parsed: '" +
                         expression + "' (variables: " + variables +
                         "; constants must be given in `Function constants`).");
      }
    return function;
  }

  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_expression(const std::string &expression, const std::string &where)
  {
    const std::string variables = dim == 2 ? "x,y,t" : "x,y,z,t";
    auto              function  = std::make_unique<dealii::FunctionParser<dim>>(1);
    try
      {
        function->initialize(variables, expression, {{"pi", M_PI}}, true);
        function->value(dealii::Point<dim>());
      }
    catch (const std::exception &e)
      {
        throw InputError(where + " cannot be parsed: '" + expression +
                         "' (a number, or an expression in " + variables + ").");
      }
    return function;
  }

  template std::unique_ptr<dealii::FunctionParser<2>>
  parse_function<2>(dealii::ParameterHandler &, const unsigned int, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<3>>
  parse_function<3>(dealii::ParameterHandler &, const unsigned int, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<2>>
  parse_expression<2>(const std::string &, const std::string &);
  template std::unique_ptr<dealii::FunctionParser<3>>
  parse_expression<3>(const std::string &, const std::string &);
} // namespace vofdem
