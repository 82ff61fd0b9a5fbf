// A program outside the project's tree, built against the installed package:
// one capillary bridge (exact Young-Laplace) and a small dry cell from micro.
// Prints "force=... volume=..." of the bridge at the arguments, then the
// porosity and coordination of a 100-sphere packing compressed dry to 10 kPa
// (micro::generate_packing, the code of rve's Packing/Packing source = generate).
#include "micro/capillary/young_laplace.h"
#include "micro/packing.h"
#include "unsat_fe2_version.h"

#include <cstdio>
#include <cstdlib>
#include <exception>

int main(int argc, char **argv)
try
{
  if (unsat_fe2::print_version_if_asked("consumer", argc, argv))
    return 0;
  if (argc != 5)
  {
    std::fprintf(stderr, "usage: consumer R1 R2 GAP SUCTION\n");
    return 2;
  }
  micro::capillary::BridgeSpec spec;
  spec.r1      = std::atof(argv[1]);
  spec.r2      = std::atof(argv[2]);
  spec.suction = std::atof(argv[4]);
  spec.gamma   = 0.0728;
  const micro::capillary::YoungLaplaceBridge bridge(spec);
  const auto s = bridge.solve(std::atof(argv[3]));
  std::printf("force=%.12g volume=%.12g\n", s.profile.force, s.profile.volume);

  micro::PackingParameters p;
  p.n_spheres  = 100;
  p.d50        = 1e-3;
  p.size_ratio = 2;
  p.seed       = 7;
  p.pressure   = 10e3;
  micro::LinearContact::Params contact; // defaults, as unsat_fe2.Contact()
  micro::LocalDamping::Params damping;
  micro::PackingReport report;
  micro::CellParameters cell;
  // the skin of rve and unsat_fe2.generate_packing: 0.3 of the mean radius
  cell.skin = 0.3 * 0.5 * p.d50;
  const micro::Packing packing =
      micro::generate_packing(p, contact, damping, cell, &report);
  std::printf("spheres=%zu porosity=%.12g coordination=%.12g\n",
              packing.size(),
              report.porosity,
              report.coordination);
  return 0;
}
catch (const std::exception &e)
{
  std::fprintf(stderr, "consumer: %s\n", e.what());
  return 1;
}
