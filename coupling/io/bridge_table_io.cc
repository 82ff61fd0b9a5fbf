#include "coupling/io/bridge_table_io.h"

#include "coupling/app/errors.h"
#include "coupling/io/hdf5_file.h"
#include "macro/choice.h"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace coupling
{
namespace
{
const char *format_tag = "unsat-fe2 bridge table 1";
using micro::capillary::BridgeTable;
using micro::capillary::BridgeTableSpec;

std::vector<double> spec_vector(const BridgeTableSpec &s)
{
  return {s.theta,
          s.ratio_max,
          s.sstar_min,
          s.sstar_max,
          double(s.n_ratio),
          double(s.sstar_per_decade),
          double(s.n_gap),
          double(s.rupture_refine)};
}

/// The names of Capillary bridges/Model, in the order of its Selection.
const macro::Choices<micro::capillary::BridgeModel> bridge_model_choices = {
    {"exact", micro::capillary::BridgeModel::exact},
    {"table", micro::capillary::BridgeModel::table},
    {"approx", micro::capillary::BridgeModel::approx}};
} // namespace

void write_bridge_table(const std::string &path, const BridgeTable &table)
{
  const auto &s = table.spec();
  const auto nr = hsize_t(s.n_ratio), ns = hsize_t(s.n_sstar()), nw = hsize_t(s.n_gap);
  const auto m = hsize_t(s.rupture_refine);
  auto f       = h5::File::create(path, "bridge table");
  f.set_attribute("format", format_tag);
  f.write("spec", spec_vector(s), {8});
  f.write("rupture", table.rupture_data(), {(nr - 1) * m + 1, (ns - 1) * m + 1});
  f.write("force", table.force_data(), {nr, ns, nw});
  f.write("fields", table.field_data(), {nr, ns, nw, hsize_t(BridgeTable::n_fields)});
  // the table's quantities are scaled by the smaller radius R1 and gamma
  // (micro/capillary/bridge_table.h)
  f.set_units("spec", "rad, then - (theta, ratio_max, sstar_min, sstar_max, counts)");
  f.set_units("rupture", "- (D_rupt / R1)");
  f.set_units("force", "- (F / (2 pi gamma R1))");
  f.set_units(
      "fields",
      "- (V / R1^3, delta1 rad, delta2 rad, A / R1^2, nn_ax / R1^2, nn_tr / R1^2, "
      "neck / R1)");
  f.commit();
}

BridgeTable read_bridge_table(const std::string &path)
{
  const auto f = h5::File::open(path, "bridge table");
  if (!f.has_attribute("format"))
    f.fail("not a bridge table (no format attribute)");
  const std::string tag = f.string_attribute("format");
  if (tag != format_tag)
    f.fail("format \"" + tag + "\" is not \"" + format_tag + "\"");
  const auto sv = f.read<double>("spec");
  if (sv.size() != 8)
    f.fail("dataset /spec must hold 8 values");
  BridgeTableSpec s;
  s.theta            = sv[0];
  s.ratio_max        = sv[1];
  s.sstar_min        = sv[2];
  s.sstar_max        = sv[3];
  s.n_ratio          = int(sv[4]);
  s.sstar_per_decade = int(sv[5]);
  s.n_gap            = int(sv[6]);
  s.rupture_refine   = int(sv[7]);
  try
  {
    return BridgeTable(
        s, f.read<double>("rupture"), f.read<double>("force"), f.read<double>("fields"));
  }
  catch (const std::invalid_argument &e)
  {
    f.fail(e.what());
  }
}

std::string bridge_table_file_name(const BridgeTableSpec &s)
{
  char buf[256];
  std::snprintf(buf,
                sizeof buf,
                "bridge_table_theta%.17g_ratio%.17g_s%.17g-%.17g_%dx%dx%dx%d.h5",
                s.theta,
                s.ratio_max,
                s.sstar_min,
                s.sstar_max,
                s.n_ratio,
                s.sstar_per_decade,
                s.n_gap,
                s.rupture_refine);
  return buf;
}

BridgeTable cached_bridge_table(const std::string &cache_dir,
                                const BridgeTableSpec &spec,
                                bool *built)
{
  spec.validate();
  if (built)
    *built = true;
  if (cache_dir.empty())
    return BridgeTable::build(spec);
  const std::string path =
      (std::filesystem::path(cache_dir) / bridge_table_file_name(spec)).string();
  if (std::filesystem::exists(path))
  {
    auto t       = read_bridge_table(path);
    const auto a = spec_vector(t.spec()), b = spec_vector(spec);
    if (a == b)
    {
      if (built)
        *built = false;
      return t;
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(cache_dir, ec);
  if (ec)
    throw std::runtime_error("bridge table cache " + cache_dir +
                             ": cannot create the directory: " + ec.message());
  auto t = BridgeTable::build(spec);
  write_bridge_table(path, t);
  return t;
}

void declare_bridge_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Capillary bridges");
  prm.declare_entry("Enabled",
                    "false",
                    Bool(),
                    "Pendular liquid bridges at a constant suction (a wet scene).");
  prm.declare_entry(
      "Suction", "10e3", Double(0.0), "Matric suction u_g - u_l [Pa] >= 0.");
  prm.declare_entry("Surface tension",
                    "0.0728",
                    Double(1e-300),
                    "Liquid-gas surface tension [N/m] > 0.");
  prm.declare_entry("Contact angle",
                    "0",
                    Double(0.0, 89.999999),
                    "Solid-liquid contact angle [deg] in [0, 90).");
  prm.declare_entry(
      "Model",
      "table",
      Selection(macro::choice_names(bridge_model_choices)),
      "exact: Young-Laplace solver per pair (reference, slow); table: "
      "interpolated exact solutions (docs/capillary.md); approx: Willett et "
      "al. (2000) at the contact volume.");
  prm.declare_entry("Table cache directory",
                    "",
                    Anything(),
                    "Directory of cached HDF5 bridge tables (empty: build without "
                    "caching).");
  prm.declare_entry("Table largest radius ratio",
                    "4",
                    Double(1.0 + 1e-9, 100),
                    "Largest R2/R1 of the table [-].");
  prm.declare_entry("Table smallest s*",
                    "0.1",
                    Double(1e-300),
                    "Smallest s R1 / gamma of the table [-] (R1 the smaller radius).");
  prm.declare_entry(
      "Table largest s*", "1e4", Double(1e-300, 1e8), "Largest s R1 / gamma [-].");
  prm.declare_entry(
      "Table ratio nodes", "7", Integer(4, 1000), "Nodes in log(R2/R1) [-].");
  prm.declare_entry(
      "Table s* nodes per decade", "6", Integer(1, 1000), "Nodes per decade of s* [-].");
  prm.declare_entry("Table gap nodes",
                    "24",
                    Integer(4, 10000),
                    "Nodes in w = sqrt(1 - D/D_rupt) per (ratio, s*) [-].");
  prm.leave_subsection();
}

micro::capillary::BridgeModel bridge_model(const std::string &name,
                                           const std::string &entry)
{
  return macro::parse_choice(name, bridge_model_choices, entry);
}

std::string to_string(const micro::capillary::BridgeModel m)
{
  return macro::choice_name(m, bridge_model_choices);
}

BridgeParameters parse_bridge_parameters(dealii::ParameterHandler &prm)
{
  BridgeParameters b;
  prm.enter_subsection("Capillary bridges");
  b.enabled                = prm.get_bool("Enabled");
  b.suction                = prm.get_double("Suction");
  b.gamma                  = prm.get_double("Surface tension");
  b.theta_deg              = prm.get_double("Contact angle");
  b.model                  = bridge_model(prm.get("Model"));
  b.cache                  = prm.get("Table cache directory");
  b.table.ratio_max        = prm.get_double("Table largest radius ratio");
  b.table.sstar_min        = prm.get_double("Table smallest s*");
  b.table.sstar_max        = prm.get_double("Table largest s*");
  b.table.n_ratio          = prm.get_integer("Table ratio nodes");
  b.table.sstar_per_decade = prm.get_integer("Table s* nodes per decade");
  b.table.n_gap            = prm.get_integer("Table gap nodes");
  b.table.theta            = b.theta_deg * 3.14159265358979323846 / 180;
  prm.leave_subsection();
  return b;
}

micro::capillary::PendularBridge::Params
check_bridge_parameters(const BridgeParameters &b, double r_min, double r_max)
{
  using micro::capillary::BridgeModel;
  micro::capillary::PendularBridge::Params p;
  p.suction             = b.suction;
  p.surface_tension     = b.gamma;
  p.contact_angle       = b.theta_deg * 3.14159265358979323846 / 180;
  p.model               = b.model;
  const std::string sub = "Capillary bridges/";
  if (b.model != BridgeModel::exact)
  {
    auto spec  = b.table;
    spec.theta = p.contact_angle;
    try
    {
      spec.validate();
    }
    catch (const std::invalid_argument &e)
    {
      throw InputError(sub + "Table ...: " + e.what());
    }
    if (!(b.suction > 0))
      throw InputError(sub +
                       "Suction = 0 needs Model = exact (the table is logarithmic in "
                       "s*)");
    if (r_min > 0)
    {
      const double lo = b.suction * r_min / b.gamma, hi = b.suction * r_max / b.gamma;
      if (lo < spec.sstar_min || hi > spec.sstar_max)
        throw InputError(sub +
                         "Table smallest s* / Table largest s*: the scene needs s* = "
                         "s R / gamma in [" +
                         std::to_string(lo) + ", " + std::to_string(hi) +
                         "], the table has [" + std::to_string(spec.sstar_min) + ", " +
                         std::to_string(spec.sstar_max) + "]");
      if (r_max / r_min > spec.ratio_max)
        throw InputError(
            sub + "Table largest radius ratio = " + std::to_string(spec.ratio_max) +
            " is below the scene's R_max/R_min = " + std::to_string(r_max / r_min));
    }
  }
  // Validate the scalar parameters without a table (the table is not built here).
  auto scalars  = p;
  scalars.model = BridgeModel::exact;
  try
  {
    scalars.validate();
  }
  catch (const std::invalid_argument &e)
  {
    throw InputError(sub + e.what());
  }
  return p;
}

micro::capillary::PendularBridge::Params
make_pendular_params(const BridgeParameters &b, double r_min, double r_max)
{
  auto p = check_bridge_parameters(b, r_min, r_max);
  if (p.model != micro::capillary::BridgeModel::exact)
  {
    auto spec  = b.table;
    spec.theta = p.contact_angle;
    try
    {
      p.table = std::make_shared<const micro::capillary::BridgeTable>(
          cached_bridge_table(b.cache, spec));
    }
    catch (const std::runtime_error &e)
    {
      // a cached file that cannot be read is input, left as it is
      throw InputError("Capillary bridges/Table cache directory: " +
                       std::string(e.what()));
    }
  }
  try
  {
    p.validate();
  }
  catch (const std::invalid_argument &e)
  {
    throw InputError("Capillary bridges/" + std::string(e.what()));
  }
  return p;
}

} // namespace coupling
