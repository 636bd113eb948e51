// Script validation (script_validator.h).
#include "skater_driver/script_validator.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace skater_driver
{
namespace
{
const char* kJoint[2] = { "arm1_joint", "arm2_joint" };

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...)
{
  char buf[512];
  va_list ap;
  va_start(ap, f);
  vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

ValidationResult fail(std::string msg)
{
  ValidationResult r;
  r.ok = false;
  r.error = std::move(msg);
  r.violations = 1;
  return r;
}

bool checkTable(const std::vector<std::vector<double>>& tab, const char* name, std::size_t n, std::size_t nj,
                std::string& err)
{
  if (tab.size() != n)
  {
    err = fmt("%s has %zu rows but times has %zu", name, tab.size(), n);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (tab[i].size() != nj)
    {
      err = fmt("%s[%zu] has %zu values but there are %zu joint names", name, i, tab[i].size(), nj);
      return false;
    }
    for (std::size_t j = 0; j < nj; ++j)
      if (!std::isfinite(tab[i][j]))
      {
        err = fmt("%s[%zu][%zu] = %g is not finite", name, i, j, tab[i][j]);
        return false;
      }
  }
  return true;
}
}  // namespace

ValidationResult validateScript(const Script& s, const ScriptLimits& lim, const std::array<double, 2>& current)
{
  // joint names: exactly arm1_joint and arm2_joint, any order
  if (s.joint_names.size() != 2)
    return fail(fmt("joint_names has %zu entries; expected exactly arm1_joint and arm2_joint", s.joint_names.size()));
  int idx[2] = { -1, -1 };  // script column of arm1, arm2
  for (int c = 0; c < 2; ++c)
  {
    int k = -1;
    for (int j = 0; j < 2; ++j)
      if (s.joint_names[c] == kJoint[j])
        k = j;
    if (k < 0)
      return fail(
          fmt("joint_names[%d] = '%s' is not a driven joint (arm1_joint, arm2_joint)", c, s.joint_names[c].c_str()));
    if (idx[k] >= 0)
      return fail(fmt("joint_names[%d] = '%s' appears twice", c, s.joint_names[c].c_str()));
    idx[k] = c;
  }
  const std::size_t n = s.times.size();
  if (n < 2)
    return fail(fmt("times has %zu knots; a script needs at least 2", n));
  std::string err;
  if (!checkTable(s.positions, "positions", n, 2, err))
    return fail(err);
  if (!s.velocities.empty() && !checkTable(s.velocities, "velocities", n, 2, err))
    return fail(err);
  if (!s.accelerations.empty() && s.velocities.empty())
    return fail("accelerations given without velocities");
  if (!s.accelerations.empty() && !checkTable(s.accelerations, "accelerations", n, 2, err))
    return fail(err);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(s.times[i]))
      return fail(fmt("times[%zu] = %g is not finite", i, s.times[i]));
    if (i == 0 && s.times[0] < 0.0)
      return fail(fmt("times[0] = %g s is negative", s.times[0]));
    if (i > 0 && !(s.times[i] > s.times[i - 1]))
      return fail(fmt("times[%zu] = %.6f s is not greater than times[%zu] = %.6f s (times must strictly increase)", i,
                      s.times[i], i - 1, s.times[i - 1]));
  }
  if (s.times.back() - s.times.front() > lim.max_duration)
    return fail(fmt("duration %.3f s exceeds max_duration %.3f s", s.times.back() - s.times.front(), lim.max_duration));

  // normalise to (arm1, arm2)
  Script ns;
  ns.joint_names = { kJoint[0], kJoint[1] };
  ns.times = s.times;
  auto reorder = [&](const std::vector<std::vector<double>>& in) {
    std::vector<std::vector<double>> out;
    out.reserve(in.size());
    for (const auto& row : in)
      out.push_back({ row[idx[0]], row[idx[1]] });
    return out;
  };
  ns.positions = reorder(s.positions);
  if (!s.velocities.empty())
    ns.velocities = reorder(s.velocities);
  if (!s.accelerations.empty())
    ns.accelerations = reorder(s.accelerations);

  double lo[2], hi[2], vmax[2];
  for (int j = 0; j < 2; ++j)
  {
    lo[j] = lim.joint[j].lower + lim.position_margin;
    hi[j] = lim.joint[j].upper - lim.position_margin;
    vmax[j] = std::min(lim.max_velocity, lim.joint[j].velocity);
  }
  // knots themselves
  for (std::size_t i = 0; i < n; ++i)
    for (int j = 0; j < 2; ++j)
    {
      const double p = ns.positions[i][j];
      if (p < lo[j] || p > hi[j])
        return fail(fmt("knot %zu (t = %.6f s): %s position %.6f rad outside [lower + margin, upper - margin] = "
                        "[%.6f, %.6f] rad",
                        i, ns.times[i], kJoint[j], p, lo[j], hi[j]));
    }
  // start matches the current position
  for (int j = 0; j < 2; ++j)
  {
    const double d = ns.positions[0][j] - current[j];
    if (!(std::abs(d) <= lim.start_tolerance))
      return fail(fmt("start: %s script starts at %.6f rad but the arm is at %.6f rad (|difference| %.6f > "
                      "start_tolerance %.6f rad)",
                      kJoint[j], ns.positions[0][j], current[j], std::abs(d), lim.start_tolerance));
  }

  // every interpolated sample
  ScriptInterpolator interp(ns);
  const double t0 = ns.times.front(), t1 = ns.times.back();
  const std::size_t samples = static_cast<std::size_t>(std::ceil((t1 - t0) / lim.sample_period)) + 1;
  ValidationResult r;
  for (std::size_t k = 0; k < samples; ++k)
  {
    const double t = std::min(t0 + k * lim.sample_period, t1);
    const Reference ref = interp.evaluate(t);
    for (int j = 0; j < 2; ++j)
    {
      std::string e;
      const std::size_t seg = interp.segmentAt(t);
      if (ref.q[j] < lo[j] || ref.q[j] > hi[j])
        e = fmt("sample %zu (t = %.6f s, between knots %zu and %zu): %s position %.6f rad outside [lower + margin, "
                "upper - margin] = [%.6f, %.6f] rad",
                k, t, seg, seg + 1, kJoint[j], ref.q[j], lo[j], hi[j]);
      else if (std::abs(ref.qd[j]) > vmax[j])
        e = fmt("sample %zu (t = %.6f s, between knots %zu and %zu): %s velocity %.6f rad/s exceeds the limit %.6f "
                "rad/s",
                k, t, seg, seg + 1, kJoint[j], ref.qd[j], vmax[j]);
      else if (std::abs(ref.qdd[j]) > lim.max_acceleration)
        e = fmt("sample %zu (t = %.6f s, between knots %zu and %zu): %s acceleration %.6f rad/s^2 exceeds the limit "
                "%.6f rad/s^2",
                k, t, seg, seg + 1, kJoint[j], ref.qdd[j], lim.max_acceleration);
      if (!e.empty())
      {
        if (r.violations == 0)
          r.error = e;
        ++r.violations;
      }
    }
  }
  if (r.violations > 0)
  {
    r.error += fmt(" (%zu violating samples in all)", r.violations);
    return r;
  }
  r.ok = true;
  r.normalized = std::move(ns);
  return r;
}

}  // namespace skater_driver
