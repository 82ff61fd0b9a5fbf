// fe2's particle output (docs/fe2.md, Output/Particle interval and Particle
// points): the committed DEM cells of chosen Gauss points written for
// ParaView (coupling/io/particle_output.h) after converged steps.
#pragma once

#include "coupling/fe2/run_loop.h"
#include "coupling/io/particle_output.h"
#include "macro/problem.h"

#include <map>
#include <memory>
#include <string>

namespace coupling
{
template <int dim>
class Fe2ParticleOutput
{
 public:
  /// Into DIR/particles (one series directory per point, points.csv). A
  /// fresh run removes an earlier DIR/particles; a restart (`resumed`) keeps
  /// the outputs up to `restart_step` (global step).
  Fe2ParticleOutput(const Fe2Parameters &p,
                    macro::Problem<dim> &problem,
                    const std::string &dir,
                    bool resumed,
                    unsigned int restart_step);
  /// After converged global step `step` (collective): writes when `step` is
  /// a multiple of Output/Particle interval.
  void after_step(unsigned int step);

 private:
  ParticleSeries &series(const std::string &name, unsigned int step);
  const Fe2Parameters &p_;
  macro::Problem<dim> &problem_;
  std::string dir_;
  bool root_ = false;
  std::map<std::string, std::unique_ptr<ParticleSeries>> series_;
  std::string points_csv_; ///< DIR/particles/points.csv: one row per output and point
};

extern template class Fe2ParticleOutput<2>;
extern template class Fe2ParticleOutput<3>;
} // namespace coupling
