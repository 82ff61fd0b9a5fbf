#include "coupling/rve/rve_wet.h"

#include "coupling/app/cli.h"

#include <stdexcept>

namespace coupling
{
void check_bridge_settings(const BridgeParameters &b, double r_min, double r_max)
{
  if (b.enabled)
    check_bridge_parameters(b, r_min, r_max);
}

} // namespace coupling
