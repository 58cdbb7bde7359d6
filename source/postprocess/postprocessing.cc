// `subsection Postprocess`: building, checking and scheduling the postprocessors, each on
// its own `Interval`.
#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/postprocess/postprocessing.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /** `subsection <Name>` of the postprocessor `name`: the name with a capital first
        letter. */
    std::string
    subsection_of(const std::string &name)
    {
      std::string section = name;
      if (!section.empty() && section[0] >= 'a' && section[0] <= 'z')
        section[0] = static_cast<char>(section[0] - 'a' + 'A');
      return section;
    }
  } // namespace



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
                      "after the last step. 0: after every step (with every row of statistics.csv, "
                      "`Statistics interval` in `subsection Output`). A postprocessor's own "
                      "`Interval` in its subsection overrides it.");
    PostprocessorRegistry<dim>::instance().declare_all_parameters(prm);
    for (const auto &name : PostprocessorRegistry<dim>::instance().names())
      {
        prm.enter_subsection(subsection_of(name));
        prm.declare_entry("Interval",
                          "",
                          Patterns::Anything(),
                          "The interval of this postprocessor (s, >= 0; 0: after every "
                          "step); empty: the `Interval` of `subsection Postprocess`.");
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }



  template <int dim>
  void
  Postprocessing<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Postprocess");
    const double interval = prm.get_double("Interval");
    postprocessors.clear();
    for (const auto &name : split_and_trim(prm.get("List"), ','))
      {
        Scheduled s;
        s.postprocessor = PostprocessorRegistry<dim>::instance().create(name, "Postprocess / List");
        s.postprocessor->parse_parameters(prm);
        const std::string section = subsection_of(name);
        prm.enter_subsection(section);
        const std::string own = trim(prm.get("Interval"));
        prm.leave_subsection();
        s.interval = interval;
        if (!own.empty())
          {
            check_input(parse_number(own, s.interval) && s.interval >= 0,
                        "`Interval` in `subsection Postprocess / subsection " + section +
                          "` must be a time >= 0 in s, or empty for the `Interval` of "
                          "`subsection Postprocess` (it is '" +
                          own + "').");
          }
        postprocessors.push_back(std::move(s));
      }
    prm.leave_subsection();
  }



  template <int dim>
  void
  Postprocessing<dim>::check(const SimulationContext<dim> &context) const
  {
    for (const auto &s : postprocessors)
      s.postprocessor->check(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::prepare(const SimulationContext<dim> &context)
  {
    for (auto &s : postprocessors)
      s.postprocessor->prepare(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::connect(const SimulationContext<dim> &context)
  {
    for (auto &s : postprocessors)
      s.postprocessor->connect(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::open_files(const SimulationContext<dim> &context, const bool resume)
  {
    // (a checkpoint without a postprocessor's state, e.g. of a scene that had none, starts
    // its files anew)
    for (auto &s : postprocessors)
      s.postprocessor->open_files(context, resume && s.last_time >= 0 ? s.last_time : -1.);
  }



  template <int dim>
  bool
  Postprocessing<dim>::Scheduled::due(const double t) const
  {
    // (a step that ends a hair before the multiple of `Interval` counts as on it)
    return last_step < 0 || interval == 0 || t >= next_time - 1e-9 * interval;
  }



  template <int dim>
  void
  Postprocessing<dim>::execute_if_due(const SimulationContext<dim> &context, const bool row)
  {
    const double t   = context.time.time;
    const auto   due = [t, row](const Scheduled &s) {
      return s.due(t) && (row || s.interval > 0);
    };
    if (std::none_of(postprocessors.begin(), postprocessors.end(), due))
      return;
    SectionTimer::Scope scope(context.timer, "postprocess");
    for (auto &s : postprocessors)
      if (due(s))
        {
          s.postprocessor->execute(context);
          s.last_time = t;
          s.last_step = context.time.step;
          // The next multiple of `Interval` after t: a regular grid of output times
          // whatever the time steps.
          s.next_time = s.interval > 0 ? s.interval * (std::floor(t / s.interval + 1e-9) + 1) : t;
        }
  }



  template <int dim>
  void
  Postprocessing<dim>::execute_at_end(const SimulationContext<dim> &context)
  {
    const long long step = context.time.step;
    if (std::all_of(postprocessors.begin(), postprocessors.end(), [step](const Scheduled &s) {
          return s.last_step == step;
        }))
      return;
    SectionTimer::Scope scope(context.timer, "postprocess");
    for (auto &s : postprocessors)
      if (s.last_step != step)
        s.postprocessor->execute(context);
  }



  template <int dim>
  void
  Postprocessing<dim>::add_statistics(Statistics &statistics) const
  {
    for (const auto &s : postprocessors)
      s.postprocessor->add_statistics(statistics);
  }



  template <int dim>
  std::string
  Postprocessing<dim>::save_state() const
  {
    // hexfloat: the schedules continue bit for bit
    std::ostringstream out;
    out << postprocessors.size() << '\n';
    for (const auto &s : postprocessors)
      {
        const std::string state = s.postprocessor->save_state();
        out << std::hexfloat << s.next_time << ' ' << s.last_time << ' ' << s.last_step << ' '
            << state.size() << '\n'
            << state;
      }
    return out.str();
  }



  template <int dim>
  void
  Postprocessing<dim>::load_state(const std::string &state)
  {
    std::istringstream in(state);
    std::size_t        n = 0;
    in >> n;
    check_input(static_cast<bool>(in) && n == postprocessors.size(),
                "Resume: the checkpoint holds " + std::to_string(n) +
                  " postprocessors, `List` in `subsection Postprocess` names " +
                  std::to_string(postprocessors.size()) +
                  "; the scene was changed since it was written. Resume with the same scene.");
    for (auto &s : postprocessors)
      {
        std::string next, last;
        std::size_t size = 0;
        in >> next >> last >> s.last_step >> size;
        s.next_time = std::strtod(next.c_str(), nullptr); // (hexfloat)
        s.last_time = std::strtod(last.c_str(), nullptr);
        in.get(); // the newline
        std::string own(size, '\0');
        in.read(own.data(), size);
        check_input(static_cast<bool>(in),
                    "Resume: the postprocessors' state in the checkpoint is cut short; "
                    "resume from a complete checkpoint.");
        s.postprocessor->load_state(own);
      }
  }



  template <int dim>
  std::vector<std::string>
  Postprocessing<dim>::output_files() const
  {
    std::vector<std::string> files;
    for (const auto &s : postprocessors)
      for (const auto &f : s.postprocessor->output_files())
        files.push_back(f);
    return files;
  }



  template class Postprocessing<2>;
  template class Postprocessing<3>;
} // namespace vofdem
