// Per-bridge stress tensors of a pendular bridge (docs/physics.md §3).
//
// Conventions:
// - e: unit vector along the line of centres from sphere 1 to sphere 2. Each
//   sphere's wetted cap has half-angle delta_i about its axis towards the
//   neighbour (e for sphere 1, -e for sphere 2); every tensor here is even in
//   e, so both use the same formulas.
// - n: outward unit normal of the solid (on caps and contact lines); on the
//   liquid-gas surface only n (x) n enters, so its sign does not matter.
// - gamma_vec: force per unit length that the meniscus exerts on the solid at
//   the contact line, gamma [sin(delta + theta) a - cos(delta + theta) rho],
//   a the cap axis, rho the radial unit vector (docs/physics.md §3).
// - Contact-line dyad order: int_Gamma gamma_vec (x) n dl, as in the study's
//   B. The integral is symmetric, so n (x) gamma_vec gives the same tensor.
// - All "moment" tensors below are in [N m] (force x length): summed over the
//   bridges of a cell and divided by its volume they give stresses in [Pa]
//   with the signs of docs/physics.md §3:
//     (1/V) sum suction_term = s chi,  (1/V) sum contact_line = B,
//     (1/V) sum interface = M,
//   and for each bridge  F L e(x)e = suction_term + contact_line + interface
//   (F the attractive force, L = r1 + r2 + D), so that with compression
//   positive (1/V) sum f_cap (x) l = -(s chi + B + M).
#pragma once

#include "micro/tensor.h"

namespace micro::capillary
{
/// int_cap n (x) n dS [m^2] of a spherical cap of radius r [m], half-angle
/// delta [rad] about the unit axis e:
/// (pi r^2 / 3)(1 - c)^2 (2 + c) I + pi r^2 c sin^2(delta) e (x) e, c = cos delta.
Mat3 cap_nn(double r, double delta, const Vec3 &e);

/// int_Gamma gamma_vec (x) n dl [N] over the contact line of a cap (radius r
/// [m], half-angle delta, contact angle theta [rad], surface tension gamma
/// [N/m]): pi gamma r sin(delta) [(2 sin(delta+theta) cos(delta) +
/// cos(delta+theta) sin(delta)) e (x) e - cos(delta+theta) sin(delta) I].
Mat3 contact_line_tensor(
    double r, double delta, double theta, double gamma, const Vec3 &e);

/// int_{S_lg} n (x) n dS [m^2] from its axial and transverse entries.
Mat3 interface_nn(double nn_axial, double nn_transverse, const Vec3 &e);

/// Geometry of one bridge, as returned by the solver or the table.
struct BridgeGeometry
{
  double r1, r2;         // [m] radii
  double delta1, delta2; // [rad] filling angles
  double volume;         // [m^3] liquid volume
  double area_lg;        // [m^2] liquid-gas area
  double nn_axial;       // [m^2] axial entry of int_{S_lg} n (x) n dS
  double nn_transverse;  // [m^2] transverse entry
};

/// The three terms of one bridge (see the top of this file), [N m].
struct BridgeTensors
{
  Mat3 caps_nn;      ///< sum_i r_i int_{S_i} n (x) n dS [m^3] (chi without V_l)
  Mat3 suction_term; ///< s (V I + caps_nn)
  Mat3 contact_line; ///< sum_i r_i int_{Gamma_i} gamma_vec (x) n dl
  Mat3 interface;    ///< gamma (A_lg I - int_{S_lg} n (x) n dS)
};

/// Tensors of a bridge along unit axis e at suction [Pa], surface tension
/// [N/m], contact angle theta [rad].
BridgeTensors bridge_tensors(
    const BridgeGeometry &g, double suction, double gamma, double theta, const Vec3 &e);

} // namespace micro::capillary
