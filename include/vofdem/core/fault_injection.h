// Fault injection for the tests of the run-time checks (issue 25): the environment variable
// VOFDEM_INJECT_NAN = "<target>:<step>[:<x>,<y>(,<z>)]" puts a NaN into one place of a run,
// so that a test can show that the checks catch it within the step and say where:
//   fluid:N:x,y      the body force of the cell around (x, y) at step N (the fluid's residual)
//   particles:N      the position of the grain with id 0 at step N (the particle accounting)
// Unset (the normal case), nothing happens and the checks cost one branch.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace vofdem
{
  struct NanInjection
  {
    bool                active = false;
    std::string         target;
    unsigned int        step = 0;
    std::vector<double> point;

    /** The injection of VOFDEM_INJECT_NAN (parsed once; inactive if unset or malformed). */
    static const NanInjection &
    get()
    {
      static const NanInjection injection = [] {
        NanInjection f;
        const char  *value = std::getenv("VOFDEM_INJECT_NAN");
        if (value == nullptr)
          return f;
        std::string       text(value);
        std::stringstream s(text);
        std::string       step, point;
        if (!std::getline(s, f.target, ':') || !std::getline(s, step, ':'))
          return f;
        f.step = static_cast<unsigned int>(std::strtoul(step.c_str(), nullptr, 10));
        if (std::getline(s, point))
          {
            std::stringstream p(point);
            std::string       c;
            while (std::getline(p, c, ','))
              f.point.push_back(std::strtod(c.c_str(), nullptr));
          }
        f.active = true;
        return f;
      }();
      return injection;
    }

    bool
    at(const char *what, const unsigned int current_step) const
    {
      return active && current_step == step && target == what;
    }
  };
} // namespace vofdem
