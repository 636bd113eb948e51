// The check of a value against its range in config/rig_physics.yaml (rig_physics.h).
#include "skater_description/rig_physics.h"

#include <sstream>
#include <stdexcept>

namespace skater_description
{
namespace rig_physics
{
namespace
{
std::string num(double x)
{
  if (std::abs(std::abs(x) - 2 * M_PI) < 1e-12)
    return x < 0 ? "-2 pi" : "2 pi";
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}
}  // namespace

void check(const char* key, double v, const std::string& shown, double lower)
{
  const Range* r = range(key);
  if (!r)
    throw std::logic_error(std::string("rig_physics.yaml has no range for '") + key + "'");
  const bool ok = std::isfinite(v) && (r->min_open ? v > r->min : v >= r->min) &&
                  (r->max_open ? v < r->max : v <= r->max) && v >= lower;
  if (ok)
    return;
  const std::string lo = *r->at_least ? std::string(r->at_least) : num(r->min);
  const std::string unit = std::string(r->unit) == "1" ? "" : std::string(" ") + r->unit;
  throw std::invalid_argument("parameter '" + (shown.empty() ? std::string(key) : shown) + "' = " + num(v) +
                              " is out of range; allowed " + (r->min_open ? "(" : "[") + lo + ", " + num(r->max) +
                              (r->max_open ? ")" : "]") + unit);
}
}  // namespace rig_physics
}  // namespace skater_description
