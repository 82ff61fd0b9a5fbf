#include "coupling/app/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace coupling
{
Json json_number(const double v, const int digits)
{
  if (!std::isfinite(v))
    return nullptr;
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  if (std::strpbrk(text, ".eEn") == nullptr) // "12", "-3": written as integers
    return std::strtoll(text, nullptr, 10);
  return std::strtod(text, nullptr);
}

std::string json_text(const Json &j)
{
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}
} // namespace coupling
