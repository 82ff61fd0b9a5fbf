#include "coupling/app/cli.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deal.II/base/exceptions.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace coupling
{
namespace
{
std::string base_name(const std::string &path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The specific part of a deal.II exception (without the stack trace header).
std::string describe(const dealii::ExceptionBase &e)
{
  std::ostringstream os;
  e.print_info(os);
  std::string s = os.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
    s.pop_back();
  const auto first = s.find_first_not_of(" \n");
  return first == std::string::npos ? s : s.substr(first);
}
} // namespace

CommandLine
parse_command_line(int argc, char **argv, const std::vector<std::string> &extra)
{
  CommandLine cl;
  cl.program = argc > 0 ? base_name(argv[0]) : "unsat-fe2";
  auto value = [&](int &i, const std::string &opt) -> std::string
  {
    if (i + 1 >= argc)
      throw InputError(cl.program + ": option " + opt + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
      cl.help = true;
    else if (a == "--check")
      cl.check_only = true;
    else if (a == "--output")
      cl.output_dir = value(i, a);
    else if (a == "--restart")
      cl.restart_dir = value(i, a);
    else if (a == "--set")
    {
      const std::string s = value(i, a);
      const auto eq       = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(cl.program + ": --set \"" + s +
                         "\" is not of the form \"Subsection/Entry=value\"");
      cl.sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    else if (std::find(extra.begin(), extra.end(), a) != extra.end())
      cl.extra.emplace_back(a, value(i, a));
    else if (a.size() > 1 && a[0] == '-')
      throw InputError(cl.program + ": unknown option " + a + " (see --help)");
    else
      cl.positional.push_back(a);
  }
  return cl;
}

void set_entry(dealii::ParameterHandler &prm,
               const std::string &path,
               const std::string &value,
               const std::string &origin)
{
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '/');)
    parts.push_back(p);
  if (parts.empty() || parts.back().empty())
    throw InputError(origin + ": \"" + path + "\" names no entry");
  for (std::size_t i = 0; i + 1 < parts.size(); ++i)
    prm.enter_subsection(parts[i]);
  try
  {
    prm.set(parts.back(), value);
  }
  catch (const dealii::ExceptionBase &e)
  {
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
    throw InputError(origin + ": cannot set entry \"" + path + "\" to \"" + value +
                     "\": " + describe(e));
  }
  for (std::size_t i = 0; i + 1 < parts.size(); ++i)
    prm.leave_subsection();
}

void read_parameters(dealii::ParameterHandler &prm,
                     const std::string &prm_file,
                     const CommandLine &cl,
                     const bool skip_undefined)
{
  {
    std::ifstream probe(prm_file);
    if (!probe)
      throw InputError(cl.program + ": cannot open parameter file \"" + prm_file +
                       "\": " + os_reason());
  }
  try
  {
    prm.parse_input(prm_file, "", skip_undefined);
  }
  catch (const dealii::ExceptionBase &e)
  {
    throw InputError(cl.program + ": error in parameter file \"" + prm_file +
                     "\": " + describe(e));
  }
  for (const auto &[path, value] : cl.sets)
    set_entry(prm, path, value, cl.program + " --set");
  if (!cl.output_dir.empty())
    set_entry(prm, "Output/Directory", cl.output_dir, cl.program + " --output");
}

void print_entries(const dealii::ParameterHandler &prm, std::ostream &out)
{
  out << "# Defaults and documentation:\n";
  prm.print_parameters(out, dealii::ParameterHandler::PRM);
  out << "\n# Allowed values:\n";
  prm.print_parameters(out, dealii::ParameterHandler::Description);
}

std::string error_line(const std::string &program, const std::string &what)
{
  const std::string own = program + ": ";
  const bool named      = what.compare(0, own.size(), own) == 0;
  return own + "error: " + (named ? what.substr(own.size()) : what);
}

std::string with_program(const std::string &program, const std::string &what)
{
  // "PROGRAM: ..." or "PROGRAM --option: ..." name the program already
  const bool named = what.compare(0, program.size(), program) == 0 &&
                     what.size() > program.size() &&
                     (what[program.size()] == ':' || what[program.size()] == ' ');
  return named ? what : program + ": " + what;
}

std::string os_reason()
{
  return std::strerror(errno);
}

namespace fs = std::filesystem;

void remove_stale_temporaries(const std::string &dir,
                              const std::vector<std::string> &names)
{
  std::error_code ec;
  for (const auto &e : fs::directory_iterator(dir, ec))
  {
    const std::string f = e.path().filename().string();
    for (const std::string &n : names)
    {
      // NAME.tmp[.PID], or the hidden .NAME.tmp of macro::write_file_atomically
      const std::string t = f.compare(0, 1, ".") == 0 ? "." + n + ".tmp" : n + ".tmp";
      if (f.compare(0, t.size(), t) != 0)
        continue;
      const std::string rest = f.substr(t.size());
      if (rest.empty() || (rest.size() > 1 && rest[0] == '.' &&
                           rest.find_first_not_of("0123456789", 1) == std::string::npos))
        fs::remove(e.path(), ec);
    }
  }
}

OutputDirectory::OutputDirectory(const std::string &dir,
                                 const std::string &program,
                                 const std::vector<std::string> &own)
    : dir_(dir)
{
  if (dir.empty())
    throw InputError(program + ": Output/Directory is empty");
  // the directories that do not exist yet, outermost first
  std::vector<fs::path> missing;
  for (fs::path p = fs::path(dir).lexically_normal(); !p.empty() && p != p.root_path();
       p          = p.parent_path())
  {
    std::error_code ec;
    if (fs::exists(p, ec))
      break;
    missing.insert(missing.begin(), p);
    if (p == p.parent_path())
      break;
  }
  // a constructor that throws runs no destructor: undo what it made itself
  auto undo = [this]()
  {
    std::error_code ec;
    for (auto it = created_.rbegin(); it != created_.rend(); ++it)
      fs::remove(*it, ec);
    created_.clear();
  };
  for (const fs::path &p : missing)
  {
    std::error_code ec;
    if (!fs::create_directory(p, ec) && !fs::is_directory(p))
    {
      undo();
      throw InputError(program + ": cannot create output directory \"" + dir +
                       "\": " + (ec ? ec.message() : "not a directory"));
    }
    created_.push_back(p.string());
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(program + ": output directory \"" + dir + "\" is not a directory");
  // a probe file: the directory may exist and still refuse files
  const fs::path probe = fs::path(dir) / (".write_probe." + std::to_string(::getpid()));
  {
    std::ofstream f(probe);
    if (!f)
    {
      const std::string why = os_reason();
      undo();
      throw InputError(program + ": cannot write into output directory \"" + dir +
                       "\": " + why);
    }
  }
  fs::remove(probe, ec);
  for (const std::string &f : own)
    if (!fs::exists(fs::path(dir) / f, ec))
      new_own_.push_back(f);
}

OutputDirectory::~OutputDirectory()
{
  if (keep_)
    return;
  std::error_code ec;
  bool only_own = true;
  for (const auto &e : fs::directory_iterator(dir_, ec))
    if (std::find(new_own_.begin(), new_own_.end(), e.path().filename().string()) ==
        new_own_.end())
      only_own = false;
  if (only_own)
    for (const std::string &f : new_own_)
      fs::remove(fs::path(dir_) / f, ec);
  for (auto it = created_.rbegin(); it != created_.rend(); ++it)
    if (fs::is_empty(*it, ec))
      fs::remove(*it, ec);
}

std::string version()
{
  return UNSAT_FE2_VERSION;
}

} // namespace coupling
