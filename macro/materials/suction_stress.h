// Suction stress p_s(s) = s chi(s) [Pa] of an unsaturated soil as a function of
// the matric suction s = u_g - u_l [Pa], from a table of (s, s chi) pairs with
// linear interpolation (docs/physics.md §4; later filled by DEM calibration of the
// capillary stress, docs/physics.md §3). The suction stress enters the
// effective stress of the skeleton as an isotropic compression,
// sigma'_c = sigma_c + p_s I (compression positive, Bishop with u_g = 0).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace macro
{
/// Piecewise linear p_s(s). Rules:
/// * suctions strictly increasing, all >= 0; values p_s >= 0; an entry at
///   s = 0 must have p_s = 0 (p_s = s chi vanishes at zero suction);
/// * below the first entry p_s is interpolated from (0, 0) to the first pair;
/// * above the last entry p_s stays at the last value (plateau);
/// * an empty table is a dry soil, p_s = 0 for every suction;
/// * s < 0 (positive pore water pressure) is an error.
class SuctionStress
{
 public:
  using Table = std::vector<std::pair<double, double>>; ///< (s [Pa], p_s [Pa])

  /// Dry soil: p_s = 0.
  SuctionStress() = default;
  /// Validates the table; errors (std::invalid_argument) name `entry` (the
  /// parameter it came from), the position and the offending pair.
  explicit SuctionStress(const Table &table,
                         const std::string &entry = "Suction stress table");
  /// Parse "s1:v1, s2:v2, ..." [Pa:Pa], e.g. "0:0, 10e3:8e3, 100e3:30e3";
  /// an empty (or blank) string is a dry soil.
  static SuctionStress parse(const std::string &text,
                             const std::string &entry = "Suction stress table");

  /// p_s(s) [Pa] for suction s [Pa] >= 0.
  double operator()(double suction) const;
  /// d p_s / d s [-] (slope of the segment; right derivative at nodes).
  double derivative(double suction) const;
  /// chi(s) = p_s / s [-] (the limit slope at s = 0).
  double chi(double suction) const;

  const Table &table() const { return values; }
  bool empty() const { return values.empty(); }
  /// The table in the parse() format.
  std::string to_string() const;

 private:
  Table values;
  std::string entry_name = "Suction stress table";
  void check_suction(double suction) const;
};
} // namespace macro
