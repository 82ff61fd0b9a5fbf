// Tabulated pendular bridges: dimensionless exact solutions (YoungLaplaceBridge)
// over radius ratio, suction and gap for one contact angle, interpolated
// (docs/physics.md §2 "Tabulation"; the study's DEM code interpolated tables of
// exact solutions linearly, here local cubic Lagrange interpolation is used).
//
// Scaling by the smaller radius R1: ratio = R2/R1 >= 1, s* = s R1 / gamma,
// D* = D / R1, F* = F / (2 pi gamma R1), V* = V / R1^3, areas / R1^2.
// Rupture is respected exactly: D*_rupt(ratio, s*) is tabulated itself and the
// gap axis of each (ratio, s*) node is the normalised coordinate
//   w = sqrt(1 - D / D_rupt)   (w = 0 at rupture, w = 1 at contact),
// in which every quantity is smooth (D(delta1) is quadratic at its maximum).
// No value beyond the interpolated rupture gap is ever returned; queries
// outside the tabulated ratio or s* range throw std::out_of_range.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace micro::capillary
{
/// Range and resolution of a bridge table.
struct BridgeTableSpec
{
  double theta         = 0.0; // [rad] contact angle in [0, pi/2)
  double ratio_max     = 4.0; // [-] largest R2/R1 (> 1)
  double sstar_min     = 0.1; // [-] smallest s R1 / gamma (> 0)
  double sstar_max     = 1e4; // [-] largest s R1 / gamma
  int n_ratio          = 7;   ///< nodes in log(ratio) (>= 4)
  int sstar_per_decade = 6;   ///< nodes per decade of s* (total >= 4)
  int n_gap            = 24;  ///< nodes in w = sqrt(1 - D/D_rupt) (>= 4)
  int rupture_refine   = 4;   ///< the D_rupt grid is this many times finer (>= 1)

  /// Throws std::invalid_argument naming the entry and its allowed range.
  void validate() const;
  int n_sstar() const;
};

/// Dimensionless bridge quantities (see the scaling above).
struct BridgeValues
{
  bool exists     = false; ///< false beyond rupture (every other field but rupture_gap 0)
  double force    = 0;     ///< F* (or F [N] from the dimensional query)
  double volume   = 0;     ///< V*  (or [m^3])
  double delta1   = 0;     ///< filling angle on sphere 1 [rad]
  double delta2   = 0;     ///< filling angle on sphere 2 [rad]
  double area_lg  = 0;     ///< A_lg* (or [m^2])
  double nn_axial = 0;     ///< axial entry of int n(x)n dS over S_lg, * (or [m^2])
  double nn_transverse = 0; ///< transverse entry, * (or [m^2])
  double neck_radius   = 0; ///< neck radius * (or [m])
  double rupture_gap   = 0; ///< D*_rupt (or [m])
};

/// A table of exact bridge solutions and its interpolation. Plain arrays, so
/// coupling/bridge_table_io can cache it in HDF5.
class BridgeTable
{
 public:
  static constexpr int n_fields = 7; ///< volume, delta1, delta2, area, nn_ax, nn_tr, neck

  /// Build with the exact solver (cost measured in docs/capillary.md).
  static BridgeTable build(const BridgeTableSpec &spec);

  /// Adopt arrays (e.g. read from a cache); sizes are checked.
  BridgeTable(const BridgeTableSpec &spec,
              std::vector<double> rupture,
              std::vector<double> force,
              std::vector<double> fields);

  const BridgeTableSpec &spec() const { return spec_; }
  /// Nodes in w of a pair curve (pair_curve, force_on_curve).
  int gap_nodes() const { return nw_; }

  /// Interpolated D*_rupt; throws std::out_of_range outside the table.
  double rupture_gap(double ratio, double sstar) const;
  /// Interpolated F* at gap D* (clamped at 0 below), 0 beyond rupture.
  double force(double ratio, double sstar, double gap) const;
  /// Table coordinates of one sphere pair (ratio and s* are fixed for its
  /// life), so a step skips the logarithms: ratio and s* in node units and the
  /// interpolated D*_rupt. 24 bytes, kept in the pair's bridge state.
  struct PairCoefficients
  {
    double x_ratio     = 0; ///< log(ratio) in ratio-node units
    double x_sstar     = 0; ///< log(s*/s*_min) in s*-node units
    double rupture_gap = 0; ///< D*_rupt
  };
  /// Throws std::out_of_range outside the table.
  PairCoefficients coefficients(double ratio, double sstar) const;
  /// F* at gap D* for prepared coordinates (0 beyond rupture); equals
  /// force(ratio, sstar, gap).
  double force(const PairCoefficients &c, double gap) const;

  /// The force curve of one sphere pair collapsed on the gap axis: F* at the
  /// nw nodes in w (interpolated in ratio and s*), for force_on_curve().
  /// Returns D*_rupt.
  double pair_curve(double ratio, double sstar, std::vector<double> &curve) const;
  /// F* at gap D* from a pair curve with its D*_rupt (0 beyond rupture):
  /// cubic in w only, the same value as force(ratio, sstar, gap) up to
  /// round-off. Mirror: micro/capillary/bridge_kernel.h repeats it per lane;
  /// change both together (tests/unit/micro_dem_simd_kernels.cc checks both).
  double force_on_curve(const double *curve, double rupture_gap, double gap) const
  {
    if (gap > rupture_gap)
      return 0.0;
    const double w = std::sqrt(1 - (gap > 0 ? gap : 0.0) / rupture_gap) * (nw_ - 1);
    int s          = int(w) - 1;
    s              = s < 0 ? 0 : (s > nw_ - 4 ? nw_ - 4 : s);
    const double t = w - s, a = t - 1, b = t - 2, c = t - 3;
    const double *v = curve + s;
    return (-a * b * c * (1.0 / 6)) * v[0] + (t * b * c * 0.5) * v[1] -
           (t * a * c * 0.5) * v[2] + (t * a * b * (1.0 / 6)) * v[3];
  }

  /// Every quantity, dimensionless.
  BridgeValues evaluate(double ratio, double sstar, double gap) const;

  /// Dimensional query for spheres r1, r2 [m] (either order; delta1 belongs to
  /// r1), suction [Pa], surface tension [N/m], gap [m]. SI results.
  BridgeValues
  evaluate(double r1, double r2, double suction, double gamma, double gap) const;

  /// Node coordinates.
  double ratio_node(int i) const;
  double sstar_node(int j) const;
  double w_node(int k) const;

  /// Raw arrays: rupture[i * ns_f + j] on the refined grid (nr_f x ns_f with
  /// nr_f = (nr - 1) m + 1, m = rupture_refine); force[(i * ns + j) * nw + k];
  /// fields[((i * ns + j) * nw + k) * n_fields + f].
  const std::vector<double> &rupture_data() const { return rupture_; }
  const std::vector<double> &force_data() const { return force_; }
  const std::vector<double> &field_data() const { return fields_; }

 private:
  struct Stencil
  {
    int start;
    double w[4];
  };
  // Coordinates of a query in coarse node units (throws out of range).
  double x_ratio(double ratio) const;
  double x_sstar(double sstar) const;
  static Stencil stencil(double x, int n);
  double rupture_at(double xr, double xs) const;

  BridgeTableSpec spec_;
  int nr_, ns_, nw_, m_, nrf_, nsf_;
  std::vector<double> rupture_, force_, fields_;
  std::vector<double> log_rupture_, log_fields_;
  double inv_log_ratio_, inv_log_sstar_, log_sstar_min_;
};

} // namespace micro::capillary
