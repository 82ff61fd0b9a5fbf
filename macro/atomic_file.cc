#include "macro/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace macro
{
void write_file_atomically(const std::string &name,
                           const std::function<void(std::ostream &)> &writer)
{
  // a hidden temporary beside the file (.NAME.tmp): a run killed while
  // writing leaves no visible half-written file, and the next write of NAME
  // reuses and renames it
  const std::string::size_type slash = name.find_last_of('/');
  const std::string tmp =
      slash == std::string::npos
          ? "." + name + ".tmp"
          : name.substr(0, slash + 1) + "." + name.substr(slash + 1) + ".tmp";
  bool good = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out)
    {
      try
      {
        writer(out);
      }
      catch (...)
      {
        out.close();
        std::remove(tmp.c_str());
        throw;
      }
      out.flush();
      good = static_cast<bool>(out);
    }
  }
  if (!good)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write the output file " + tmp + " (for " + name +
                             ")");
  }
  if (std::rename(tmp.c_str(), name.c_str()) != 0)
  {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + name + ": " + why);
  }
}

void write_file_atomically(const std::string &name, const std::string &text)
{
  write_file_atomically(name, [&](std::ostream &out) { out << text; });
}
} // namespace macro
