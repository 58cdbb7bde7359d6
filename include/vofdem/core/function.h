// Functions of space and time given as expressions in the prm (muparser syntax).
#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>

namespace vofdem
{
  /**
   * Declare `Function expression` (components separated by ';') and
   * `Function constants` (`a=1, b=2`) in the current subsection. The variables
   * are x, y (, z) and t; the constant pi is predefined.
   */
  void
  declare_function(dealii::ParameterHandler &prm,
                   const std::string        &default_expression,
                   const std::string        &documentation);

  /**
   * Parse the function declared in the current subsection with
   * `n_components` components; a syntax error or a wrong number of components
   * is an InputError naming `where` (the subsection path).
   */
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_function(dealii::ParameterHandler &prm,
                 const unsigned int        n_components,
                 const std::string        &where);

  /**
   * A scalar function of x, y (, z) and t from one expression (a number is a constant; pi
   * is predefined), for entries that hold a formula themselves; a syntax error is an
   * InputError naming `where` (the entry and its subsection).
   */
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>>
  parse_expression(const std::string &expression, const std::string &where);
} // namespace vofdem
