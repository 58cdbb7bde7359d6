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
#include <filesystem>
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



    /**
     * Before deal.II reads a scene: each file of the scene and of its `include`s (found as
     * deal.II finds them: relative to the working directory) must be a regular file, no file
     * may include itself through a chain (deal.II would recurse until the stack ends), and
     * the scene must set something (an empty file would run every default).
     */
    void
    check_scene_files(const std::string &filename, std::vector<std::string> &chain, bool &any)
    {
      std::error_code   ec;
      const auto        status = std::filesystem::status(filename, ec);
      const std::string where  = chain.empty() ? "" : " (included from '" + chain.back() + "')";
      check_input(std::filesystem::exists(status),
                  "Cannot open the scene file '" + filename + "'" + where + ".");
      check_input(std::filesystem::is_regular_file(status),
                  "The scene file '" + filename + "'" + where +
                    " is not a file (a directory?): `include` and the command line take a "
                    "prm file.");
      const std::string key = std::filesystem::weakly_canonical(filename, ec).string();
      for (std::size_t k = 0; k < chain.size(); ++k)
        if (std::filesystem::weakly_canonical(chain[k], ec).string() == key)
          {
            std::string cycle;
            for (std::size_t m = k; m < chain.size(); ++m)
              cycle += "'" + chain[m] + "' includes ";
            throw InputError("The scene's `include`s form a cycle: " + cycle + "'" + filename +
                             "' again. Remove the `include` that closes it.");
          }
      std::ifstream file(filename);
      check_input(static_cast<bool>(file),
                  "Cannot open the scene file '" + filename + "'" + where + ".");
      chain.push_back(filename);
      std::string line;
      while (std::getline(file, line))
        {
          const auto hash = line.find('#');
          if (hash != std::string::npos)
            line.erase(hash);
          const auto first = line.find_first_not_of(" \t\r");
          if (first == std::string::npos)
            continue;
          line.erase(0, first);
          line.erase(line.find_last_not_of(" \t\r") + 1);
          any = true;
          if (line.rfind("include ", 0) == 0 || line.rfind("INCLUDE ", 0) == 0)
            {
              std::string included = line.substr(8);
              included.erase(0, included.find_first_not_of(" \t"));
              check_scene_files(included, chain, any);
            }
        }
      chain.pop_back();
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
      std::vector<std::string> chain;
      bool                     any = false;
      check_scene_files(filename, chain, any);
      check_input(any,
                  "The scene file '" + filename +
                    "' sets nothing (it is empty or all comments): a scene sets at least "
                    "`Dimension` or includes another scene; see prm/ for examples.");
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
