// Potentiometer calibration: angle = gain * counts + offset per arm, fitted from readings at the
// two hard stops whose angles are known (memo section 4.1: 0.848 and 5.370 rad, the URDF limits),
// with the fit's residual; saved to / loaded from YAML.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace skater_driver
{
/// One arm's potentiometer map.
struct PotMap
{
  double gain = 0.0;      ///< [rad/count]
  double offset = 0.0;    ///< [rad]
  double residual = 0.0;  ///< RMS residual of the fit [rad] (0 for a nominal map)
  std::size_t samples = 0;

  double angle(double counts) const
  {
    return gain * counts + offset;
  }
  double counts(double angle) const
  {
    return (angle - offset) / gain;
  }
};

/// Both arms' maps, plus the counts range that a healthy potentiometer can produce.
struct PotCalibration
{
  std::array<PotMap, 2> arm;
  bool fitted = false;  ///< false: nominal map from the config, not measured
  std::string stamp;    ///< free text (when/where fitted)

  /// @throw std::runtime_error naming the file and the key on a missing/bad value.
  static PotCalibration loadYaml(const std::string& path);
  /// @throw std::runtime_error if the file cannot be written.
  void saveYaml(const std::string& path) const;
  /// Empty if usable, else why (gain zero/non-finite, ...).
  std::string check() const;
};

/// Least-squares line through (counts, angle) for readings at the lower stop (angle `lower`)
/// and at the upper stop (`upper`). With readings at two angles only, the line passes through
/// the two cluster means; the residual is the RMS of angle - (gain counts + offset).
/// @throw std::invalid_argument if a cluster is empty or the two clusters' counts coincide.
PotMap fitPotentiometer(const std::vector<double>& counts_at_lower, double lower,
                        const std::vector<double>& counts_at_upper, double upper);

}  // namespace skater_driver
