// `subsection Postprocess`: building, checking and scheduling the postprocessors.
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/postprocess/postprocessing.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  Postprocessing<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Postprocess");
    prm.declare_entry("List",
                      "",
                      Patterns::MultipleSelection(PostprocessorRegistry<dim>::instance().pattern()),
                      "Comma-separated postprocessors to run, each with its subsection here. " +
                        PostprocessorRegistry<dim>::instance().documentation());
    prm.declare_entry("Interval",
                      "0",
                      Patterns::Double(0.),
                      "Run the postprocessors at the first state, whenever the simulated time "
                      "reaches the next multiple of this (s; cycles in `Method = steady`), and "
                      "after the last step. 0: after every step.");
    PostprocessorRegistry<dim>::instance().declare_all_parameters(prm);
    prm.leave_subsection();
  }



  template <int dim>
  void
  Postprocessing<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Postprocess");
    interval = prm.get_double("Interval");
    postprocessors.clear();
    for (const auto &name : split_and_trim(prm.get("List"), ','))
      {
        postprocessors.push_back(
          PostprocessorRegistry<dim>::instance().create(name, "Postprocess / List"));
        postprocessors.back()->parse_parameters(prm);
      }
    prm.leave_subsection();
  }



  template <int dim>
  void
  Postprocessing<dim>::check(const SimulationContext<dim> &context) const
  {
    for (const auto &p : postprocessors)
      p->check(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::open_files(const SimulationContext<dim> &context, const bool resume)
  {
    // (a checkpoint without the postprocessors' state, e.g. of a scene that had none,
    // starts their files anew)
    const bool continued = resume && last_scheduled_time >= 0;
    for (auto &p : postprocessors)
      p->open_files(context, continued ? last_scheduled_time : -1.);
  }



  template <int dim>
  void
  Postprocessing<dim>::execute_if_due(const SimulationContext<dim> &context)
  {
    const double t = context.time.time;
    // (a step that ends a hair before the multiple of `Interval` counts as on it)
    if (postprocessors.empty() ||
        (last_scheduled_step >= 0 && interval > 0 && t < next_time - 1e-9 * interval))
      return;
    SectionTimer::Scope scope(context.timer, "postprocess");
    for (auto &p : postprocessors)
      p->execute(context);
    last_scheduled_time = t;
    last_scheduled_step = context.time.step;
    // The next multiple of `Interval` after t: a regular grid of output times whatever
    // the time steps.
    next_time = interval > 0 ? interval * (std::floor(t / interval + 1e-9) + 1) : t;
  }



  template <int dim>
  void
  Postprocessing<dim>::execute_at_end(const SimulationContext<dim> &context)
  {
    if (postprocessors.empty() || last_scheduled_step == context.time.step)
      return;
    SectionTimer::Scope scope(context.timer, "postprocess");
    for (auto &p : postprocessors)
      p->execute(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::add_statistics(Statistics &statistics) const
  {
    for (const auto &p : postprocessors)
      p->add_statistics(statistics);
  }



  template <int dim>
  std::string
  Postprocessing<dim>::save_state() const
  {
    // hexfloat: the schedule continues bit for bit
    std::ostringstream out;
    out << std::hexfloat << next_time << ' ' << last_scheduled_time << ' ' << last_scheduled_step
        << ' ' << postprocessors.size() << '\n';
    for (const auto &p : postprocessors)
      {
        const std::string state = p->save_state();
        out << state.size() << '\n' << state;
      }
    return out.str();
  }



  template <int dim>
  void
  Postprocessing<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    std::string        next, last;
    std::size_t        n = 0;
    in >> next >> last >> last_scheduled_step >> n;
    next_time           = std::strtod(next.c_str(), nullptr); // (hexfloat)
    last_scheduled_time = std::strtod(last.c_str(), nullptr);
    check_input(static_cast<bool>(in) && n == postprocessors.size(),
                "Resume: the checkpoint holds " + std::to_string(n) +
                  " postprocessors, `List` in `subsection Postprocess` names " +
                  std::to_string(postprocessors.size()) +
                  "; the scene was changed since it was written. Resume with the same scene.");
    for (auto &p : postprocessors)
      {
        std::size_t size = 0;
        in >> size;
        in.get(); // the newline
        std::string own(size, '\0');
        in.read(own.data(), size);
        p->load_state(own);
      }
  }



  template <int dim>
  std::vector<std::string>
  Postprocessing<dim>::output_files() const
  {
    std::vector<std::string> files;
    for (const auto &p : postprocessors)
      for (const auto &f : p->output_files())
        files.push_back(f);
    return files;
  }



  template class Postprocessing<2>;
  template class Postprocessing<3>;
} // namespace vofdem
