// Exact pendular liquid bridge between two spheres at controlled suction
// (Young-Laplace, gravity neglected), docs/physics.md §2.
//
// The meniscus is a surface of revolution about the line of centres (axis x,
// from sphere 1 to sphere 2) with profile y(x) and tangent angle alpha. With
// c = F/(2 pi gamma) and k = s/(2 gamma) the first integral
//   F = 2 pi gamma y cos(alpha) + pi s y^2
// makes the profile explicit in alpha (e.g. Lian, Thornton & Adams 1993,
// J. Colloid Interface Sci. 161:138; Gras et al. 2011 for the suction form):
//   y = 2c / (cos a + q),  q = sqrt(cos^2 a + 4 k c),
//   dx/da = y cos a / q,   ds/da = y / q   (s = arc length),
// integrated here by adaptive Gauss-Kronrod (15/7) quadrature over
// [alpha1, alpha2], with alpha1 = delta1 + theta - pi/2 at sphere 1 and
// alpha2 = pi/2 - delta2 - theta at sphere 2. A direct arc-length ODE
// integration (classical RK4) is provided as an independent cross-check.
//
// Overlap: for a gap D < 0 the bridge of D = 0 is used (the common clamp); the
// returned `gap` field says which gap was solved.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace micro::capillary
{
/// Physical data of one sphere pair with a pendular bridge.
struct BridgeSpec
{
  double r1      = 1e-3;  // [m] radius of sphere 1
  double r2      = 1e-3;  // [m] radius of sphere 2
  double suction = 1e3;   // [Pa] matric suction u_g - u_l >= 0
  double gamma   = 0.073; // [N/m] surface tension > 0
  double theta   = 0.0;   // [rad] contact angle in [0, pi/2)

  /// Throws std::invalid_argument naming the entry and its allowed range.
  void validate() const;
};

/// Geometry and integrals of the meniscus profile for a given filling angle
/// delta1 (one point of the curve D(delta1) at fixed suction).
struct BridgeProfile
{
  bool valid           = false;  ///< false: no profile meets sphere 2 for this delta1
  double delta1        = 0;      // [rad] filling angle on sphere 1
  double delta2        = 0;      // [rad] filling angle on sphere 2
  double force         = 0;      // [N] attraction positive (first integral)
  double gap           = 0;      // [m] surface gap D of this profile (may be < 0)
  double volume        = 0;      // [m^3] liquid volume (caps of the spheres removed)
  double volume_rev    = 0;      // [m^3] pi int y^2 dx, the body of revolution
  double area_lg       = 0;      // [m^2] liquid-gas area
  double nn_axial      = 0;      // [m^2] axial entry of int_{S_lg} n (x) n dS
  double nn_transverse = 0;      // [m^2] each transverse entry of the same integral
  double neck_radius   = 0;      // [m] smallest radius of the profile
  double alpha1 = 0, alpha2 = 0; // [rad] tangent angles at the contact lines
  double x_span = 0;             // [m] axial distance between contact lines
};

/// Stable-branch bridge at a given gap (or no bridge).
struct BridgeSolution
{
  bool exists        = false; ///< false beyond rupture (every other field 0)
  double gap         = 0;     // [m] gap solved (input clamped at 0)
  double rupture_gap = 0;     // [m] D_rupt(s) of this pair
  BridgeProfile profile;      ///< the stable (larger delta1, larger volume) profile
};

/// Exact Young-Laplace bridge of one sphere pair at fixed suction. The
/// rupture gap (maximum of D(delta1)) is computed once at construction.
/// Both orders of radii are accepted (shooting starts on sphere 1; if that
/// does not reach contact and sphere 1 is the larger, the swapped pair is
/// solved). Limitation: at low suction (s* = s R1 / gamma below about 0.1)
/// and R2/R1 above about 4 the stable branch can reach the top of the smaller
/// sphere's force curve before contact; solve() then throws std::logic_error.
class YoungLaplaceBridge
{
 public:
  /// Validates `spec` (std::invalid_argument on bad input) and locates the
  /// rupture point.
  explicit YoungLaplaceBridge(const BridgeSpec &spec);

  const BridgeSpec &spec() const { return spec_; }

  /// Only the rupture profile of `spec`, found by maximising D(delta1) near
  /// `delta1_hint` [rad] (a neighbouring solution; full scan if the maximum is
  /// not within a factor 1.5 of it). For building tables.
  static BridgeProfile rupture_near(const BridgeSpec &spec, double delta1_hint);

  /// Profile through the contact line at filling angle delta1 [rad] on
  /// sphere 1, by quadrature of the explicit-in-alpha form.
  BridgeProfile profile(double delta1) const;

  /// The same by direct RK4 integration of x' = cos a, y' = sin a,
  /// a' = cos a / y + s / gamma in arc length with `steps` steps (cross-check;
  /// delta2 comes from the first integral, the end is located by Newton).
  BridgeProfile profile_ode(double delta1, int steps = 20000) const;

  /// delta2 [rad] that matches the force of filling angle delta1 on the
  /// rising part of sphere 2's force curve; negative when none exists.
  double delta2_of(double delta1) const;

  /// Rupture gap D_rupt(s) [m]: the maximum of D(delta1).
  double rupture_gap() const { return rupture_.gap; }
  /// Filling angle delta1 [rad] at rupture.
  double rupture_delta1() const { return rupture_.delta1; }
  /// The profile at rupture.
  const BridgeProfile &rupture_profile() const { return rupture_; }

  /// Stable bridge at surface gap D [m] (D < 0 is clamped to 0). Returns
  /// exists = false for D > D_rupt.
  BridgeSolution solve(double gap) const;

  /// Grand potential Omega = gamma A_lg - gamma cos(theta) A_sl + s V [J] of
  /// a profile (docs/physics.md §2); F = dOmega/dD at fixed s.
  double grand_potential(const BridgeProfile &p) const;

 private:
  struct NoScan
  {
  };
  YoungLaplaceBridge(const BridgeSpec &spec, NoScan);
  BridgeProfile maximise_gap(double a, double b) const;
  BridgeProfile mirrored(const BridgeProfile &q) const; // swap the spheres' roles

  BridgeSpec spec_;
  double k_;                 // [1/m] s / (2 gamma)
  double delta1_top_;        // [rad] largest delta1 scanned
  std::vector<double> grid_; // scanned delta1 values
  std::vector<double> grid_gap_;
  std::vector<char> grid_valid_;
  BridgeProfile rupture_;
  // When sphere 1 is the larger one and shooting from it does not reach
  // contact (low suction, the small sphere's filling angle tops out), the
  // solver of the swapped pair answers solve() and the rupture.
  std::shared_ptr<const YoungLaplaceBridge> mirror_;
};

/// Adaptive Gauss-Kronrod (7/15) quadrature of a vector integrand
/// f(x, out[N]) over [a, b] to relative tolerance `rel_tol` per component
/// (relative to the integral of |f|), at most `max_panels` bisections.
template <int N, typename F>
std::array<double, N> integrate_gk15(
    const F &f, double a, double b, double rel_tol = 1e-13, int max_panels = 400);

/// The same starting from the panels between consecutive `breaks`.
template <int N, typename F>
std::array<double, N> integrate_gk15(const F &f,
                                     const std::vector<double> &breaks,
                                     double rel_tol = 1e-13,
                                     int max_panels = 400);

} // namespace micro::capillary

#include "micro/capillary/quadrature.h"
