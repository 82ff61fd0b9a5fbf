// Where tensors of a Gauss point cross the seam between the scales
// (docs/design.md "Conventions"): micro/ uses Eigen 3x3 matrices, compression (and
// contraction) positive; macro/ uses deal.II SymmetricTensor, tension (and
// extension) positive. Every conversion of a point's strain, stress and
// tangent between the two goes through the functions of this header (the DEM
// point, coupling/point/dem_material_point.cc, and the Python point,
// coupling/python/point.cc). This header is not the only place where a sign
// flips: others flip it on purpose, for what a user reads or for one scalar:
// - coupling/io/histories.cc writes every tensor compression positive
//   (0 - value, so no -0), the continuum's s chi = p_s I included;
// - macro::Problem's field output (macro/problem.cc, output_results: the cell
//   averages total_stress_*, effective_stress_*) writes them compression
//   positive;
// - macro::Problem::compute_reaction (macro/problem.cc) returns the footing
//   force compression positive (-(f_int - f_ext) summed over the footing dofs),
//   hence curve.csv's reaction and pressure;
// - coupling/fe2/run_loop.cc (context.initial_stress) builds the macro initial
//   stress tension positive from the compression-positive surcharge q and
//   depth: sigma_yy = -q + gamma y (y <= 0);
// - coupling/fe2/dem_runs.cc (target_at) takes the cell's vertical target
//   stress as -sigma_yy of that macro initial stress (compression positive);
// - macro/materials/mohr_coulomb.cc (mohr_coulomb_utilisation) orders the
//   principal stresses compression positive for the Lode-angle envelope.
// Inside micro/ the velocity gradient L has the physical sign while strain is
// compression positive (micro/cell_impl.h: strain -= dt sym(L)), so
// path_control (coupling/calibration/cell_tests.h) imposes its
// compression-positive rate r as L_yy = -r (isotropic: L = -r I).
//
// Tangents: d sigma_t / d eps_t = d(-sigma_c) / d(-eps_c) = d sigma_c / d eps_c,
// so a stiffness is the same in both conventions; only its storage differs.
#pragma once

#include <array>
#include <macro/material_point.h>
#include <micro/tensor.h>

namespace coupling
{
/// Compression-positive micro stress [Pa] -> tension-positive macro stress
/// [Pa]. The Love-Weber stress is symmetric only when moments balance; its
/// symmetric part is taken.
macro::Stress3 to_macro_stress(const micro::Mat3 &sigma_compression);

/// Tension-positive macro stress [Pa] -> compression-positive micro stress [Pa].
micro::Mat3 to_micro_stress(const macro::Stress3 &sigma_tension);

/// Tension-positive macro small strain [-] -> compression-positive micro
/// strain [-] (symmetric matrix).
micro::Mat3 to_micro_strain(const macro::Strain3 &eps_tension);

/// Compression-positive micro strain [-] -> tension-positive macro strain [-]
/// (symmetric part).
macro::Strain3 to_macro_strain(const micro::Mat3 &eps_compression);

/// Velocity gradient L = d eps / T [1/s] that imposes the tension-positive
/// strain increment `d_eps` [-] over the time `duration` [s] in a periodic
/// cell (L_ij = dv_i/dx_j, physical sign; symmetric: no rigid rotation).
micro::Mat3 velocity_gradient(const macro::Strain3 &d_eps, double duration);

/// Stiffness as a full 3x3x3x3 array C[i][j][k][l] [Pa] (Eigen-side work
/// arrays of coupling) -> deal.II SymmetricTensor<4,3>, symmetrised in
/// (i, j) and in (k, l) (minor symmetries); the major symmetry is not
/// enforced.
using Stiffness81 = std::array<std::array<std::array<std::array<double, 3>, 3>, 3>, 3>;
macro::Tangent3 to_macro_tangent(const Stiffness81 &c);

/// Frobenius norm of a symmetric tensor (strain or stress).
double frobenius(const macro::Strain3 &t);

/// Relative asymmetry |C - C^T| / |C| of a tangent under the major
/// transposition (ij)<->(kl) [-] (0 for an empty tangent).
double major_asymmetry(const macro::Tangent3 &c);

} // namespace coupling
