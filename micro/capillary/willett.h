// Closed-form bridge approximation of Willett, Adams, Johnson & Seville (2000),
// "Capillary bridges between two spherical bodies", Langmuir 16:9396-9405:
// the simple force expression for a bridge of volume V at separation S,
//   F = 2 pi R gamma cos(theta) / (1 + 2.1 S^ + 10 S^2^),  S^ = (S/2) sqrt(R/V),
// and the rupture distance
//   S_c = (1 + theta/2) (V*^(1/3) + 0.1 V*^(2/3)) R,  V* = V / R^3, theta [rad].
// The forms are those quoted in docs/physics.md §2 (and, with the same coefficients
// written for the full separation, 1.05 S sqrt(R/V) + 2.5 S^2 R/V, in
// MercuryDPM's LiquidBridgeWilletInteraction); the original paper was not at
// hand to check. Unequal spheres use the Derjaguin radius R = 2 R1 R2/(R1+R2)
// in both (Willett's own unequal-sphere rupture fit is not used).
//
// Willett's formulas are at fixed volume. Under suction control the bridge
// volume is taken once, when the bridge forms at contact, from the exact
// (or tabulated) solution at that suction; it is then held constant. Its
// error against the exact constant-suction bridge is measured in
// docs/capillary.md.
#pragma once

namespace micro::capillary
{
struct Willett
{
  /// Derjaguin radius 2 R1 R2 / (R1 + R2) [m].
  static double radius(double r1, double r2) { return 2 * r1 * r2 / (r1 + r2); }

  /// Rupture separation S_c [m] of a bridge of volume [m^3], radii [m],
  /// contact angle theta [rad].
  static double rupture_gap(double r1, double r2, double theta, double volume);

  /// Attractive force [N] at surface gap [m] (clamped at 0 for overlap),
  /// zero beyond rupture_gap.
  static double
  force(double r1, double r2, double gamma, double theta, double volume, double gap);
};

} // namespace micro::capillary
