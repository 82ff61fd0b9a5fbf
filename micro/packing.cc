#include "micro/packing.h"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace micro
{
void PackingParameters::validate() const
{
  auto bad = [](const std::string &what)
  { throw std::invalid_argument("Packing: " + what); };
  if (n_spheres < 2)
    bad("number of spheres must be >= 2 (got " + std::to_string(n_spheres) + ")");
  if (!(d50 > 0.0 && std::isfinite(d50)))
    bad("D50 must be > 0 [m] (got " + std::to_string(d50) + ")");
  if (!(size_ratio >= 1.0 && size_ratio <= 20.0))
    bad("size ratio D_max/D_min must be in [1, 20] (got " + std::to_string(size_ratio) +
        ")");
  if (!(initial_solid_fraction > 0.0 && initial_solid_fraction <= 0.3))
    bad("initial solid fraction of the cloud must be in (0, 0.3] (got " +
        std::to_string(initial_solid_fraction) + ")");
  if (!(pressure > 0.0 && std::isfinite(pressure)))
    bad("pressure must be > 0 [Pa] (got " + std::to_string(pressure) + ")");
  if (!(target_porosity < 0.9))
    bad("target porosity must be < 0.9 (got " + std::to_string(target_porosity) + ")");
  if (target_porosity > 0.0 && target_porosity < 0.2)
    bad("target porosity " + std::to_string(target_porosity) +
        " is impossible for a sphere packing (must be >= 0.2, or <= 0 for none)");
  if (!(pressure_tolerance > 0.0 && pressure_tolerance < 1.0))
    bad("pressure tolerance must be in (0, 1)");
  if (!(unbalanced_tolerance > 0.0 && unbalanced_tolerance < 1.0))
    bad("unbalanced force tolerance must be in (0, 1)");
  if (!(max_strain_rate >= 0.0) || !std::isfinite(max_strain_rate))
    bad("max strain rate must be >= 0 [1/s]");
}

Packing random_cloud(const PackingParameters &p)
{
  p.validate();
  const std::size_t n = p.n_spheres;
  const double d_min  = 2.0 * p.d50 / (1.0 + p.size_ratio);
  const double d_max  = p.size_ratio * d_min;
  std::mt19937_64 rng(p.seed);
  // Draw with the raw engine so the result does not depend on the library's
  // distribution implementation.
  auto uniform = [&rng]() { return (rng() >> 11) * (1.0 / 9007199254740992.0); };

  Packing pk;
  pk.radius.resize(n);
  double vs = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    pk.radius[i] = 0.5 * (d_min + (d_max - d_min) * uniform());
    vs += 4.0 / 3.0 * M_PI * std::pow(pk.radius[i], 3);
  }
  const double side = std::cbrt(vs / p.initial_solid_fraction);
  pk.h              = Mat3::Identity() * side;
  pk.position.resize(n);

  // Random sequential insertion on a hash grid of cell size d_max.
  const int nb    = std::max(1, static_cast<int>(side / d_max));
  const double bs = side / nb;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nb) * nb * nb);
  auto cell_of = [&](double c)
  {
    int k = static_cast<int>(c / bs);
    return std::min(nb - 1, std::max(0, k));
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt)
    {
      const Vec3 x(uniform() * side, uniform() * side, uniform() * side);
      const int cx = cell_of(x[0]), cy = cell_of(x[1]), cz = cell_of(x[2]);
      bool ok = true;
      for (int dz = -1; dz <= 1 && ok; ++dz)
        for (int dy = -1; dy <= 1 && ok; ++dy)
          for (int dx = -1; dx <= 1 && ok; ++dx)
          {
            const int gx = (cx + dx + nb) % nb, gy = (cy + dy + nb) % nb,
                      gz = (cz + dz + nb) % nb;
            for (std::uint32_t j : grid[gx + nb * (gy + nb * gz)])
            {
              Vec3 dxv = pk.position[j] - x;
              for (int k = 0; k < 3; ++k)
                dxv[k] -= side * std::round(dxv[k] / side);
              const double rr = pk.radius[i] + pk.radius[j];
              if (dxv.squaredNorm() < rr * rr)
              {
                ok = false;
                break;
              }
            }
          }
      if (ok)
      {
        pk.position[i] = x;
        grid[cx + nb * (cy + nb * cz)].push_back(static_cast<std::uint32_t>(i));
        placed = true;
      }
    }
    if (!placed)
      throw std::runtime_error("Packing: could not place sphere " + std::to_string(i) +
                               " without overlap; lower the initial solid fraction");
  }
  return pk;
}

Packing generate_packing(const PackingParameters &p,
                         const LinearContact::Params &contact,
                         const LocalDamping::Params &damping,
                         const CellParameters &cellp,
                         PackingReport *report,
                         const std::function<void(const std::string &)> &log)
{
  p.validate();
  contact.validate();
  damping.validate();
  cellp.validate();
  Packing cloud = random_cloud(p);
  // the packing has the spheres asked for: a cell too small fails here
  CellParameters generation = cellp;
  generation.replicate_thin = false;
  DryCell cell(cloud, {contact}, {damping}, generation);
  const double rate =
      p.max_strain_rate > 0.0 ? p.max_strain_rate : 1e-4 / cell.time_step();
  BoundaryControl ctrl = BoundaryControl::isotropic(p.pressure, rate);

  cell.set_control(ctrl);

  auto say = [&](const std::string &s)
  {
    if (log)
      log(s);
  };
  double mu      = contact.friction;
  auto converged = [&](const CellMeasure &m)
  {
    double err = 0.0; // each normal component, not only the mean
    for (int k = 0; k < 3; ++k)
      err = std::max(err, std::abs(m.stress(k, k) - p.pressure));
    return err < p.pressure_tolerance * p.pressure &&
           m.unbalanced < p.unbalanced_tolerance && m.contacts > 0;
  };
  std::uint64_t steps = 0;
  auto stage          = [&](const std::string &name)
  {
    const std::uint64_t every = 200;
    while (true)
    {
      if (steps >= p.max_steps)
      {
        std::ostringstream m;
        m << "Packing: no equilibrium at p = " << p.pressure << " Pa after " << steps
          << " steps (p = " << cell.measure().inv.p
          << " Pa, unbalanced = " << cell.measure().unbalanced
          << "); raise 'max steps' or the damping";
        throw std::runtime_error(m.str());
      }
      cell.step(every);
      steps += every;
      if (steps % 10000 == 0)
      {
        std::ostringstream m;
        m << "packing " << name << ": step " << steps << " p = " << cell.measure().inv.p
          << " Pa porosity = " << cell.measure().porosity
          << " unbalanced = " << cell.measure().unbalanced << " friction = " << mu;
        say(m.str());
      }
      if (converged(cell.measure()))
        break;
    }
  };
  stage("compression");
  if (p.target_porosity > 0.0)
  {
    while (cell.measure().porosity > p.target_porosity && mu > 1e-3)
    {
      mu *= 0.5;
      cell.params<LinearContact>().friction = mu;
      stage("densification");
    }
    cell.params<LinearContact>().friction = contact.friction;
    stage("friction restored");
  }
  if (report)
  {
    const CellMeasure &m  = cell.measure();
    report->porosity      = m.porosity;
    report->pressure      = m.inv.p;
    report->unbalanced    = m.unbalanced;
    report->friction_used = p.target_porosity > 0.0 ? mu : contact.friction;
    report->coordination  = m.coordination;
    report->steps         = steps;
  }
  {
    std::ostringstream m;
    m << "packing done: " << steps << " steps, porosity " << cell.measure().porosity
      << " (target " << p.target_porosity << "), p = " << cell.measure().inv.p
      << " Pa, coordination " << cell.measure().coordination;
    say(m.str());
  }
  Packing out = cell.packing();
  return out;
}

} // namespace micro
