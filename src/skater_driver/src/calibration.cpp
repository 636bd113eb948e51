// Potentiometer fit and YAML persistence (calibration.h).
#include "skater_driver/calibration.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace skater_driver
{
PotMap fitPotentiometer(const std::vector<double>& counts_at_lower, double lower,
                        const std::vector<double>& counts_at_upper, double upper)
{
  if (counts_at_lower.empty() || counts_at_upper.empty())
    throw std::invalid_argument("calibration fit needs readings at both hard stops");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  auto add = [&](const std::vector<double>& v, double y) {
    for (double x : v)
    {
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++n;
    }
  };
  add(counts_at_lower, lower);
  add(counts_at_upper, upper);
  const double den = n * sxx - sx * sx;
  if (!(std::abs(den) > 1e-9 * n * sxx))
    throw std::invalid_argument("calibration fit: the readings at the two stops do not differ");
  PotMap m;
  m.gain = (n * sxy - sx * sy) / den;
  m.offset = (sy - m.gain * sx) / n;
  double ss = 0;
  for (double x : counts_at_lower)
    ss += std::pow(lower - m.angle(x), 2);
  for (double x : counts_at_upper)
    ss += std::pow(upper - m.angle(x), 2);
  m.residual = std::sqrt(ss / n);
  m.samples = n;
  return m;
}

std::string PotCalibration::check() const
{
  for (int i = 0; i < 2; ++i)
  {
    const PotMap& m = arm[i];
    if (!std::isfinite(m.gain) || m.gain == 0.0)
      return "arm" + std::to_string(i + 1) + ".gain = " + std::to_string(m.gain) + " must be finite and non-zero";
    if (!std::isfinite(m.offset))
      return "arm" + std::to_string(i + 1) + ".offset is not finite";
  }
  return "";
}

PotCalibration PotCalibration::loadYaml(const std::string& path)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error("calibration file '" + path + "': " + e.what());
  }
  PotCalibration c;
  for (int i = 0; i < 2; ++i)
  {
    const std::string key = "arm" + std::to_string(i + 1) + "_joint";
    const YAML::Node n = root[key];
    if (!n)
      throw std::runtime_error("calibration file '" + path + "': key '" + key + "' missing");
    try
    {
      c.arm[i].gain = n["gain"].as<double>();
      c.arm[i].offset = n["offset"].as<double>();
      c.arm[i].residual = n["residual"] ? n["residual"].as<double>() : 0.0;
      c.arm[i].samples = n["samples"] ? n["samples"].as<std::size_t>() : 0;
    }
    catch (const std::exception& e)
    {
      throw std::runtime_error("calibration file '" + path + "': '" + key + ".gain/offset': " + e.what());
    }
  }
  c.fitted = root["fitted"] ? root["fitted"].as<bool>() : true;
  c.stamp = root["stamp"] ? root["stamp"].as<std::string>() : "";
  const std::string err = c.check();
  if (!err.empty())
    throw std::runtime_error("calibration file '" + path + "': " + err);
  return c;
}

void PotCalibration::saveYaml(const std::string& path) const
{
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("skater_driver potentiometer calibration: angle [rad] = gain [rad/count] * counts + offset");
  out << YAML::BeginMap;
  out << YAML::Key << "fitted" << YAML::Value << fitted;
  out << YAML::Key << "stamp" << YAML::Value << stamp;
  for (int i = 0; i < 2; ++i)
  {
    out << YAML::Key << ("arm" + std::to_string(i + 1) + "_joint") << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "gain" << YAML::Value << arm[i].gain;
    out << YAML::Key << "offset" << YAML::Value << arm[i].offset;
    out << YAML::Key << "residual" << YAML::Value << arm[i].residual;
    out << YAML::Key << "samples" << YAML::Value << arm[i].samples;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  std::ofstream f(path);
  if (!f)
    throw std::runtime_error("cannot write calibration file '" + path + "'");
  f << out.c_str() << "\n";
  if (!f)
    throw std::runtime_error("error writing calibration file '" + path + "'");
}

}  // namespace skater_driver
