// HDF5 cache of capillary bridge tables (micro::capillary::BridgeTable).
// A table is a few 10^4 doubles that take seconds to build with the exact
// solver; runs keep them in a cache directory, one file per resolution and
// contact angle, written to a temporary file and renamed (a crash never
// leaves a broken table). Layout: root attribute "format" =
// "unsat-fe2 bridge table 1"; datasets /spec (theta [rad], ratio_max,
// sstar_min, sstar_max, n_ratio, sstar_per_decade, n_gap, rupture_refine),
// /rupture [nr_f x ns_f], /force [nr x ns x nw], /fields [nr x ns x nw x 7]
// (micro/capillary/bridge_table.h gives the meaning of each entry).
#pragma once

#include "micro/capillary/bridge_table.h"
#include "micro/capillary/pendular_bridge.h"

#include <deal.II/base/parameter_handler.h>
#include <string>

namespace coupling
{
/// Write `table` to `path` (temporary file + rename). Throws
/// std::runtime_error naming the file on failure.
void write_bridge_table(const std::string &path,
                        const micro::capillary::BridgeTable &table);

/// Read a table written by write_bridge_table. Throws std::runtime_error
/// naming the file when it is missing, not a bridge table, or inconsistent.
micro::capillary::BridgeTable read_bridge_table(const std::string &path);

/// File name (no directory) that identifies a table's contact angle, range
/// and resolution.
std::string bridge_table_file_name(const micro::capillary::BridgeTableSpec &spec);

/// The table of `spec` from `cache_dir` if a file with exactly that spec is
/// there; otherwise build it (exact solver) and store it there. An empty
/// cache_dir builds without caching. `built` (optional) tells which happened.
micro::capillary::BridgeTable
cached_bridge_table(const std::string &cache_dir,
                    const micro::capillary::BridgeTableSpec &spec,
                    bool *built = nullptr);

/// The capillary part of a .prm file (subsection "Capillary bridges").
struct BridgeParameters
{
  bool enabled     = false;  ///< a wet scene
  double suction   = 10e3;   ///< [Pa]
  double gamma     = 0.0728; ///< surface tension [N/m]
  double theta_deg = 0.0;    ///< contact angle [deg]
  micro::capillary::BridgeModel model =
      micro::capillary::BridgeModel::table; ///< Model: exact | table | approx
  std::string cache = "";                   ///< table cache directory ("" = no cache)
  micro::capillary::BridgeTableSpec
      table; ///< range and resolution (theta set from theta_deg)
};

/// The bridge model of its entry name (exact | table | approx); throws
/// std::invalid_argument naming `entry` and the allowed values.
micro::capillary::BridgeModel
bridge_model(const std::string &name,
             const std::string &entry = "Capillary bridges/Model");
/// The entry name of a bridge model.
std::string to_string(micro::capillary::BridgeModel m);

/// Declare subsection "Capillary bridges" (entries: Enabled, Suction, Surface
/// tension, Contact angle, Model, Table cache directory, Table largest radius
/// ratio, Table smallest s*, Table largest s*, Table ratio nodes, Table s*
/// nodes per decade, Table gap nodes), each with its unit and range.
void declare_bridge_parameters(dealii::ParameterHandler &prm);

/// Read the subsection declared above (prm positioned at the top level).
BridgeParameters parse_bridge_parameters(dealii::ParameterHandler &prm);

/// PendularBridge parameters of a scene with radii in [r_min, r_max] [m]: the
/// table (model table or approx) is read from the cache or built. An
/// InputError names the entry when the table does not cover the scene (s* =
/// suction r / gamma or the radius ratio outside it) or a value is invalid.
micro::capillary::PendularBridge::Params
make_pendular_params(const BridgeParameters &b, double r_min, double r_max);

/// The checks of make_pendular_params without building or reading the table
/// (for `--check`); r_min <= 0 means the radii are not known yet and skips the
/// coverage check. Returns the parameters without a table.
micro::capillary::PendularBridge::Params
check_bridge_parameters(const BridgeParameters &b, double r_min, double r_max);

} // namespace coupling
