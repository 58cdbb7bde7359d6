// Scene files: reading in three passes, declarations of every module.
#include <deal.II/base/exceptions.h>

#include <vofdem/adaptivity/adaptivity.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/scene.h>
#include <vofdem/core/simulation.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    void
    declare_for_dim(ParameterHandler &prm, const std::vector<std::string> &boundary_names)
    {
      prm.declare_entry("Dimension",
                        "2",
                        Patterns::Integer(2, 3),
                        "Space dimension of the scene: 2 or 3 (one binary runs both).");
      SimulationControlParameters::declare_parameters(prm);
      MeshParameters::declare_parameters(prm, dim);
      OutputParameters::declare_parameters(prm);
      CheckpointParameters::declare_parameters(prm);
      Simulation<dim>::declare_parameters(prm);
      Adaptivity<dim>::declare_parameters(prm);
      const auto &physics = PhysicsRegistry<dim>::instance().entries();
      for (const auto &entry : physics)
        entry.declare_parameters(prm);

      prm.enter_subsection("Boundary conditions");
      for (const auto &name : boundary_names)
        {
          prm.enter_subsection(name);
          for (const auto &entry : physics)
            if (entry.declare_boundary_parameters)
              entry.declare_boundary_parameters(prm);
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }

    /** Edit distance of two names, ignoring case. */
    unsigned int
    distance(const std::string &a, const std::string &b)
    {
      std::vector<unsigned int> row(b.size() + 1);
      for (unsigned int j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (unsigned int i = 1; i <= a.size(); ++i)
        {
          unsigned int diagonal = row[0];
          row[0]                = i;
          for (unsigned int j = 1; j <= b.size(); ++j)
            {
              const unsigned int above = row[j];
              const bool         same  = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                std::tolower(static_cast<unsigned char>(b[j - 1]));
              row[j]   = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
              diagonal = above;
            }
        }
      return row[b.size()];
    }

    /**
     * For "No entry with name <X>" or an unknown subsection <X>: " Did you mean
     * `Y` in `subsection Z`?" with the closest declared name, or "".
     */
    std::string
    suggestion(const ParameterHandler &prm, const std::string &message)
    {
      std::string unknown;
      const auto  entered = message.find("subsection to be entered: ");
      const auto  name_at = message.find("name <");
      std::string parent; // the subsection path the unknown one was looked for in
      if (entered != std::string::npos)
        {
          unknown        = trim(message.substr(entered + 26));
          const auto dot = unknown.rfind('.');
          if (dot != std::string::npos)
            {
              parent  = unknown.substr(0, dot);
              unknown = unknown.substr(dot + 1);
            }
        }
      else if (name_at != std::string::npos && message.find('>', name_at) != std::string::npos)
        unknown = message.substr(name_at + 6, message.find('>', name_at) - name_at - 6);
      if (unknown.empty())
        return "";

      std::ostringstream listing;
      try
        {
          prm.print_parameters(listing, ParameterHandler::ShortPRM);
        }
      catch (...)
        {
          return "";
        }
      std::istringstream       lines(listing.str());
      std::string              line, best, best_path;
      std::vector<std::string> path;
      unsigned int             best_distance = std::numeric_limits<unsigned int>::max();
      const auto               consider      = [&](const std::string &candidate) {
        const unsigned int d = distance(unknown, candidate);
        if (d < best_distance)
          {
            best_distance = d;
            best          = candidate;
            best_path.clear();
            for (const auto &p : path)
              best_path += (best_path.empty() ? "" : " / ") + std::string("subsection ") + p;
          }
      };
      std::vector<std::string> siblings;
      while (std::getline(lines, line))
        {
          const std::string text = trim(line);
          if (text.rfind("subsection ", 0) == 0)
            {
              consider(trim(text.substr(11)));
              std::string here;
              for (const auto &p : path)
                here += (here.empty() ? "" : ".") + p;
              if (entered != std::string::npos && here == parent)
                siblings.push_back(trim(text.substr(11)));
              path.push_back(trim(text.substr(11)));
            }
          else if (text == "end" && !path.empty())
            path.pop_back();
          else if (text.rfind("set ", 0) == 0)
            consider(trim(text.substr(4, text.find('=') - 4)));
        }
      if (best.empty() || best_distance > std::max<std::size_t>(2, unknown.size() / 3))
        {
          if (siblings.empty() || siblings.size() > 12)
            return "";
          std::string list;
          for (const auto &name : siblings)
            list += (list.empty() ? "" : ", ") + name;
          return " The subsections there are: " + list + ".";
        }
      return " Did you mean `" + best + "`" + (best_path.empty() ? "" : " in `" + best_path + "`") +
             "?";
    }



    /** Parse with deal.II and turn its exceptions into a one-line InputError. */
    void
    parse(ParameterHandler &prm, const std::string &filename, const bool skip_undefined)
    {
      try
        {
          prm.parse_input(filename, "", skip_undefined, false);
        }
      catch (const ExceptionBase &e)
        {
          std::ostringstream info;
          e.print_info(info);
          std::string       message = one_line(info.str());
          const std::string hint    = suggestion(prm, message);
          if (!message.empty() && message.back() != '.')
            message += '.';
          throw InputError(message + hint + " (`vofdem --print-parameters` lists every entry.)");
        }
    }
  } // namespace



  std::string
  one_line(const std::string &text)
  {
    std::string result;
    bool        space = false;
    for (const char c : text)
      {
        if (std::isspace(static_cast<unsigned char>(c)))
          space = !result.empty();
        else
          {
            if (space)
              result += ' ';
            result += c;
            space = false;
          }
      }
    return result;
  }



  void
  declare_scene_parameters(ParameterHandler               &prm,
                           const unsigned int              dim,
                           const std::vector<std::string> &boundary_names)
  {
    if (dim == 2)
      declare_for_dim<2>(prm, boundary_names);
    else
      declare_for_dim<3>(prm, boundary_names);
  }



  Scene
  read_scene(const std::string &filename)
  {
    {
      std::ifstream file(filename);
      check_input(static_cast<bool>(file), "Cannot open the scene file '" + filename + "'.");
    }

    // Pass 0: the dimension, which the defaults of later entries depend on.
    ParameterHandler dimension_only;
    dimension_only.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "");
    parse(dimension_only, filename, true);
    const unsigned int dim = dimension_only.get_integer("Dimension");

    // Pass 1: the mesh, to know the boundary names.
    ParameterHandler first;
    declare_scene_parameters(first, dim, {});
    parse(first, filename, true);
    MeshParameters mesh;
    mesh.parse_parameters(first, dim);
    const BoundaryInfo boundaries = mesh.boundary_info(dim);

    // Pass 2: everything, strictly.
    Scene scene;
    scene.dim = dim;
    scene.prm = std::make_unique<ParameterHandler>();
    declare_scene_parameters(*scene.prm, dim, boundaries.all_names());
    parse(*scene.prm, filename, false);
    return scene;
  }
} // namespace vofdem
