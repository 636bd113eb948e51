// Potentiometer/ADC and optical encoder models (sensors.h).
#include "skater_sim/sensors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skater_sim
{
namespace
{
void check(bool ok, const std::string& key, double v, const std::string& range)
{
  if (!ok)
  {
    std::ostringstream os;
    os << "parameter '" << key << "' = " << v << " is out of range; allowed " << range;
    throw std::invalid_argument(os.str());
  }
}
}  // namespace

void PotParams::validate(const std::string& key) const
{
  check(adc_bits >= 8 && adc_bits <= 16, key + "/adc_bits", adc_bits, "[8, 16]");
  check(std::isfinite(zero_angle) && zero_angle >= -1 && zero_angle <= 1, key + "/zero_angle", zero_angle,
        "[-1, 1] rad");
  check(std::isfinite(range) && range >= 4.6 && range <= 2 * M_PI, key + "/range", range,
        "[4.6, 2 pi] rad (must cover the arm's travel)");
  check(std::isfinite(gain_error) && std::abs(gain_error) <= 0.1, key + "/gain_error", gain_error, "[-0.1, 0.1]");
  check(std::isfinite(offset_error) && std::abs(offset_error) <= 200, key + "/offset_error", offset_error,
        "[-200, 200] counts");
  check(std::isfinite(noise_counts) && noise_counts >= 0 && noise_counts <= 50, key + "/noise_counts", noise_counts,
        "[0, 50] counts");
}

void EncoderParams::validate(const std::string& key) const
{
  check(counts_per_rev >= 4 && counts_per_rev <= (1 << 20), key + "/counts_per_rev", counts_per_rev,
        "[4, 1048576] counts/rev");
}

double Pot::expected(double psi) const
{
  const double full = double((1 << p_.adc_bits) - 1);
  return (1.0 + p_.gain_error) * (psi - p_.zero_angle) / p_.range * full + p_.offset_error;
}

double Pot::nominalAngle(double counts) const
{
  const double full = double((1 << p_.adc_bits) - 1);
  return p_.zero_angle + counts / full * p_.range;
}

uint16_t Pot::sample(double psi, std::mt19937_64& rng)
{
  if (fault_ == PotFault::kStuck)
    return last_;
  if (fault_ == PotFault::kDisconnected)
    return last_ = 0;
  const double full = double((1 << p_.adc_bits) - 1);
  double x = expected(psi);
  if (p_.noise_counts > 0)
    x += p_.noise_counts * noise_(rng);
  x = std::round(x);
  x = std::max(0.0, std::min(full, x));
  last_ = static_cast<uint16_t>(x);
  return last_;
}

int64_t Encoder::count(double psi3) const
{
  // 1e-9 count of slack so that exact multiples of an edge (2 pi k / cpr) count as reached
  const double c = std::floor(psi3 * p_.counts_per_rev / (2 * M_PI) + 1e-9);
  return static_cast<int64_t>(c) - zero_ + glitch_;
}

void Encoder::zeroAt(double psi3)
{
  zero_ = static_cast<int64_t>(std::floor(psi3 * p_.counts_per_rev / (2 * M_PI) + 1e-9));
  glitch_ = 0;
}

}  // namespace skater_sim
