// The error type for bad input: one clear line naming the parameter and the fix.
#pragma once

#include <stdexcept>
#include <string>

namespace vofdem
{
  /**
   * Thrown for anything the user can fix in the scene file or on the command
   * line. main() prints what() as one line and exits with status 1, before any
   * work is done. All ranks check input collectively and throw together.
   */
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * Thrown when a running simulation fails (NaN, solver failure, lost
   * particles): the message says where and when.
   */
  class RunError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * An input error found by one rank alone in the middle of the work (a function of the
   * scene that evaluates to NaN or infinity at some point): main() prints it from the rank
   * that found it and stops every rank (exit status 1).
   */
  class LocalInputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /** Throw InputError(message) unless condition holds. */
  inline void
  check_input(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }
} // namespace vofdem
