// Parsed functions with a clear error for bad expressions.
#include <deal.II/lac/vector.h>

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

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



  namespace
  {
    /**
     * A FunctionParser that refuses a value that is not finite (NaN, infinity) with the
     * entry, the expression and the point: a function of the scene that breaks somewhere
     * (sqrt of a negative number, a division by zero) is named where it breaks, not later
     * as a divergence of the run.
     */
    template <int dim>
    class CheckedFunctionParser : public dealii::FunctionParser<dim>
    {
    public:
      CheckedFunctionParser(const unsigned int n_components,
                            std::string        where,
                            std::string        expression)
          : dealii::FunctionParser<dim>(n_components)
          , where(std::move(where))
          , expression(std::move(expression))
      {}

      double
      value(const dealii::Point<dim> &p, const unsigned int component = 0) const override
      {
        const double v = dealii::FunctionParser<dim>::value(p, component);
        if (!std::isfinite(v))
          fail(p, v);
        return v;
      }

      void
      vector_value(const dealii::Point<dim> &p, dealii::Vector<double> &values) const override
      {
        // component by component through the parser's own value(): deal.II's vector_value
        // may call the virtual value() again
        for (unsigned int c = 0; c < values.size(); ++c)
          {
            values[c] = dealii::FunctionParser<dim>::value(p, c);
            if (!std::isfinite(values[c]))
              fail(p, values[c]);
          }
      }

    private:
      [[noreturn]] void
      fail(const dealii::Point<dim> &p, const double v) const
      {
        std::ostringstream m;
        m.precision(6);
        m << where << " gives "
          << (std::isnan(v) ? "NaN" :
              v > 0         ? "+inf" :
                              "-inf")
          << " at (" << p << "), t = " << this->get_time() << ": '" << expression
          << "' must be finite everywhere in the domain at every time (a square root or "
             "logarithm of a negative number, a division by zero?).";
        throw LocalInputError(m.str());
      }

      const std::string where, expression;
    };
  } // namespace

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
        check_input(std::isfinite(constants[trim(item.substr(0, eq))]),
                    "`Function constants` in `" + where + "`: '" + item +
                      "' is not a finite number.");
      }
    const auto components = split_and_trim(expression, ';');
    check_input(components.size() == n_components,
                "`Function expression` in `" + where + "` has " +
                  std::to_string(components.size()) + " components separated by ';', but " +
                  std::to_string(n_components) + " are needed.");

    const std::string variables = dim == 2 ? "x,y,t" : "x,y,z,t";
    auto              function =
      std::make_unique<CheckedFunctionParser<dim>>(n_components,
                                                   "`Function expression` in `" + where + "`",
                                                   expression);
    try
      {
        function->initialize(variables, components, constants, true);
        // muparser compiles lazily: evaluate once so that a syntax error shows now.
        // (the parser's own evaluation: a value that is not finite at the origin is no
        // syntax error, the domain may exclude the origin)
        for (unsigned int c = 0; c < n_components; ++c)
          function->dealii::template FunctionParser<dim>::value(dealii::Point<dim>(), c);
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
    auto              function = std::make_unique<CheckedFunctionParser<dim>>(1, where, expression);
    try
      {
        function->initialize(variables, expression, {{"pi", M_PI}}, true);
        function->dealii::template FunctionParser<dim>::value(dealii::Point<dim>());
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
