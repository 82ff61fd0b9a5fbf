// Particle files for ParaView (docs/rve.md "Particle output"): a
// ParticleSnapshot written as three VTK unstructured-grid files through
// deal.II's DataOutBase::write_vtu (spheres as vertices, contacts and bridges
// as lines, the box as one hexahedron), each with a .pvd time series
// (DataOutBase::write_pvd_record). Every file is written under a hidden
// temporary name and renamed (macro::write_file_atomically), so a killed run
// leaves complete files only.
#pragma once

#include "coupling/io/particle_snapshot.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace coupling
{
class ParticleSeries
{
 public:
  /// The series in `directory` (created if absent). Without `resume`, old
  /// files of a series there (spheres_*, interactions_*, box_*, the .pvd
  /// files) are removed first. Throws std::runtime_error naming the
  /// directory when it cannot be created.
  explicit ParticleSeries(const std::string &directory, bool resume = false);
  /// A run that failed: remove the files this object wrote (unless keep());
  /// the .pvd files then list the earlier invocations' outputs (resume) or
  /// are removed.
  ~ParticleSeries();
  ParticleSeries(const ParticleSeries &)            = delete;
  ParticleSeries &operator=(const ParticleSeries &) = delete;

  /// Write snapshot `s` as output number `index` (file names
  /// spheres_NNNNNN.vtu, interactions_NNNNNN.vtu, box_NNNNNN.vtu) at `time`
  /// [s] (the .pvd time), and rewrite the three .pvd files.
  void write(const ParticleSnapshot &s, std::size_t index, double time);
  /// A restarted run: add the records of earlier outputs (number, time)
  /// whose files exist, without writing them.
  void adopt(std::size_t index, double time);
  /// The run succeeded: keep the files.
  void keep() { keep_ = true; }
  const std::string &directory() const { return dir_; }
  std::size_t outputs() const { return records_.size(); }

 private:
  void write_records() const;
  std::string dir_;
  std::vector<std::pair<double, std::size_t>> records_; ///< time, index
  std::vector<std::string> written_;                    ///< by this object
  bool keep_   = false;
  bool resume_ = false;
};

/// The file name of output `index` of series `what` (spheres, interactions, box).
std::string particle_file_name(const std::string &what, std::size_t index);

} // namespace coupling
