// The choices of how the macro problem solves (Macro/Solution strategy,
// Macro/Linear solver): enums only, so that the parameters (macro/parameters.h)
// name them without the problem (macro/problem.h). Their .prm names are read
// in macro/parameters.cc.
#pragma once

namespace macro
{
/// How a load step finds its state (docs/fe2.md, "Solution strategies").
enum class SolutionStrategy
{
  /// Newton-Raphson to the tolerance in every step (the step is cut when it
  /// does not converge).
  newton,
  /// Implicit-explicit: one linear solve per step with the tangent of the
  /// committed state (its out-of-balance force included), the points run once
  /// to the new strain, and what is left out of balance is carried into the
  /// next step's right-hand side. No iteration, so no stall at a peak; the
  /// error is of first order in the step size.
  impl_ex,
  /// Quasi-static explicit dynamics: central differences in a pseudo-time
  /// with a lumped, stiffness-scaled mass and local non-viscous damping; no
  /// tangent solve. Each load step is a fixed number of time steps, and the
  /// points advance once per time step along their strain path.
  explicit_dynamics
};

/// The linear solver of every solve (Macro/Linear solver).
enum class LinearSolver
{
  direct, ///< MUMPS
  cg,     ///< conjugate gradients with BoomerAMG (symmetric operator)
  gmres   ///< GMRES with BoomerAMG
};
} // namespace macro
