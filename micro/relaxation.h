// Relaxation of a cell to static equilibrium under a fixed boundary (L = 0):
// the parameters of FIRE, the fast inertial relaxation engine (Bitzek,
// Bitzek, Koskinen, Gumbsch & Gumbsch, Phys. Rev. Lett. 97, 170201, 2006),
// used by Cell::relax_fire.
//
// After every DEM step (forces f(t) of the step, velocities v(t + dt/2)):
//   P = sum_i f_i . v_i + t_i . w_i                      (power [W])
//   P > 0:  v_i <- (1 - alpha) v_i + alpha |v| a_i / |a|,  a_i = f_i / m_i
//           w_i <- (1 - alpha) w_i + alpha |w| b_i / |b|,  b_i = t_i / I_i
//           (|v|, |a|, |w|, |b|: norms of the 3N-vectors), and after more than
//           n_min such steps in a row: alpha <- f_alpha alpha and
//           dt <- min(f_inc dt, max_time_step_factor dt_0);
//   P <= 0: v = w = 0, alpha <- alpha_start, dt <- max(f_dec dt, dt_0).
// The mixing steers the motion along the out-of-balance forces (as
// accelerations, so that spheres of different mass move alike); the freeze
// removes the kinetic energy whenever the motion runs uphill. The body
// effects (local damping) stay as they are. dt_0 is the cell's own time step
// (restored at the end); max_time_step_factor = 1 keeps it fixed.
#pragma once

#include <stdexcept>
#include <string>

namespace micro
{
struct FireParameters
{
  unsigned n_min              = 5;    ///< P > 0 steps before dt and alpha move [-]
  double f_inc                = 1.1;  ///< time step growth factor [-]
  double f_dec                = 0.5;  ///< time step cut factor at a freeze [-]
  double alpha_start          = 0.1;  ///< mixing at the start and after a freeze [-]
  double f_alpha              = 0.99; ///< mixing decay factor [-]
  double max_time_step_factor = 1.0;  ///< largest dt / cell's dt [-] (1: fixed dt)

  /// Throws std::invalid_argument naming the bad entry.
  void validate() const
  {
    auto bad = [](const std::string &what, double v)
    {
      throw std::invalid_argument("FIRE relaxation: " + what + " (got " +
                                  std::to_string(v) + ")");
    };
    if (n_min > 1000)
      bad("n_min must be in [0, 1000]", n_min);
    if (!(f_inc >= 1.0 && f_inc <= 2.0))
      bad("f_inc must be in [1, 2]", f_inc);
    if (!(f_dec > 0.0 && f_dec <= 1.0))
      bad("f_dec must be in (0, 1]", f_dec);
    if (!(alpha_start >= 0.0 && alpha_start < 1.0))
      bad("alpha_start must be in [0, 1)", alpha_start);
    if (!(f_alpha > 0.0 && f_alpha <= 1.0))
      bad("f_alpha must be in (0, 1]", f_alpha);
    if (!(max_time_step_factor >= 1.0 && max_time_step_factor <= 5.0))
      bad("max time step factor must be in [1, 5]", max_time_step_factor);
  }
};

} // namespace micro
