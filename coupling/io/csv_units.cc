#include "coupling/io/csv_units.h"

#include <map>
#include <sstream>

namespace coupling
{
namespace
{
bool starts_with(const std::string &s, const std::string &p)
{
  return s.compare(0, p.size(), p) == 0;
}
bool ends_with(const std::string &s, const std::string &p)
{
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

const std::map<std::string, std::string> &named_units()
{
  static const std::map<std::string, std::string> u = {
      // rve history.csv (docs/rve.md)
      {"step", "-"},
      {"time", "s"},
      {"p", "Pa"},
      {"q", "Pa"},
      {"lode_deg", "deg"},
      {"porosity", "-"},
      {"coordination", "-"},
      {"unbalanced", "-"},
      {"kinetic_energy", "J"},
      {"inertial_number", "-"},
      {"lw_q", "Pa"},
      {"wall_identity_residual", "-"},
      {"wall_contacts", "-"},
      {"box_x", "m"},
      {"box_y", "m"},
      {"box_z", "m"},
      {"Sr", "-"},
      {"liquid_fraction", "-"},
      {"bridges", "-"},
      {"contact_bridges", "-"},
      {"distant_bridges", "-"},
      {"overlapping_menisci", "-"},
      {"suction", "Pa"},
      {"identity_residual", "-"},
      // fe2 curve.csv (docs/fe2.md)
      {"stage", "text"},
      {"load_factor", "-"},
      {"gravity_factor", "-"},
      {"reaction", "N/m"}, // of the half model in 2D; a 3D curve: "N" (overrides)
      {"newton_iterations", "-"},
      {"newton_at_floor", "-"},
      {"residual_ratio", "-"},
      {"cuts", "-"},
      {"failed_share", "-"},
      {"new_failed_share", "-"},
      {"max_utilisation", "-"},
      {"band_to_surface", "-"},
      {"kinetic_energy_ratio", "-"},
      {"motion_ratio", "-"},
      {"mean_degree_of_saturation", "-"},
      {"mean_unit_weight_N_m3", "N/m^3"},
      {"trial", "-"},
      {"strength_reduction_factor", "-"},
      {"stable", "-"},
      {"steps", "-"},
      {"dem_trials", "-"},
      {"dem_steps", "-"},
      {"dem_points_run", "-"},
      {"dem_warnings", "-"},
      {"dem_s_max", "s"},
      {"dem_s_mean", "s"},
      {"imbalance", "-"},
      {"particle_steps_per_s", "1/s"},
      {"repartitioned_cells", "-"},
      {"weight_imbalance_before", "-"},
      {"weight_imbalance_after", "-"},
      {"weight_cell_max", "-"},
      // fe2 particles/points.csv (docs/fe2.md)
      {"series", "text"},
      {"point", "-"},
      {"utilisation", "-"},
      {"spheres", "-"},
      {"lines", "-"},
      {"contacts", "-"},
      {"measured_contacts", "-"},
      {"measured_bridges", "-"},
  };
  return u;
}

/// xx yy zz xy xz yz of a tensor column, and the wet tensors' p and dyx
bool is_component(const std::string &s)
{
  for (const char *c : {"xx", "yy", "zz", "xy", "xz", "yz", "yx", "zx", "zy", "p", "dyx"})
    if (s == c)
      return true;
  return false;
}
} // namespace

std::string csv_unit(const std::string &column)
{
  const auto &u = named_units();
  if (const auto it = u.find(column); it != u.end())
    return it->second;
  // a unit written into the name: settlement_m, pressure_Pa, wall_time_s, ...
  for (const char *suffix : {"_m", "_Pa", "_s"})
    if (ends_with(column, suffix))
      return std::string(suffix + 1);
  const std::string::size_type us = column.find('_');
  if (us != std::string::npos && is_component(column.substr(us + 1)))
  {
    const std::string t = column.substr(0, us);
    if (t == "eps")
      return "-"; // strain, compression positive
    // stresses: total, wall box Love-Weber, the wet decomposition
    for (const char *s :
         {"sig", "lw", "sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff"})
      if (t == s)
        return "Pa";
  }
  return "?";
}

std::string csv_units_line(const std::string &header,
                           const std::map<std::string, std::string> &overrides)
{
  std::string h = header;
  while (!h.empty() && (h.back() == '\n' || h.back() == '\r'))
    h.pop_back();
  std::string line = csv_units_prefix;
  std::istringstream in(h);
  std::string name;
  bool first = true;
  while (std::getline(in, name, ','))
  {
    const auto o = overrides.find(name);
    line += (first ? "" : ",") + (o != overrides.end() ? o->second : csv_unit(name));
    first = false;
  }
  return line + "\n";
}

std::string with_units_line(const std::string &csv,
                            const std::map<std::string, std::string> &overrides)
{
  const std::string::size_type nl = csv.find('\n');
  if (nl == std::string::npos || starts_with(csv.substr(nl + 1), "# units:"))
    return csv;
  return csv.substr(0, nl + 1) + csv_units_line(csv.substr(0, nl), overrides) +
         csv.substr(nl + 1);
}
} // namespace coupling
