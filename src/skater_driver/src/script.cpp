// C2 script interpolation (see script.h).
#include "skater_driver/script.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace skater_driver
{
std::array<double, 6> quinticHermite(double p0, double v0, double a0, double p1, double v1, double a1, double h)
{
  const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  const double dp = p1 - p0;
  return { { p0, v0, 0.5 * a0, (20.0 * dp - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
             (-30.0 * dp + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h4),
             (12.0 * dp - 6.0 * (v1 + v0) * h - (a0 - a1) * h2) / (2.0 * h5) } };
}

namespace
{
// Clamped cubic spline second derivatives (zero end slopes), Thomas algorithm.
std::vector<double> clampedSplineM(const std::vector<double>& t, const std::vector<double>& p)
{
  const std::size_t n = t.size();
  std::vector<double> a(n), b(n), c(n), d(n), m(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (i == 0)
    {
      const double h = t[1] - t[0];
      a[i] = 0;
      b[i] = 2 * h;
      c[i] = h;
      d[i] = 6 * ((p[1] - p[0]) / h);
    }
    else if (i == n - 1)
    {
      const double h = t[i] - t[i - 1];
      a[i] = h;
      b[i] = 2 * h;
      c[i] = 0;
      d[i] = 6 * (0.0 - (p[i] - p[i - 1]) / h);
    }
    else
    {
      const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
      a[i] = h0;
      b[i] = 2 * (h0 + h1);
      c[i] = h1;
      d[i] = 6 * ((p[i + 1] - p[i]) / h1 - (p[i] - p[i - 1]) / h0);
    }
  }
  for (std::size_t i = 1; i < n; ++i)
  {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  m[n - 1] = d[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;)
    m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
  return m;
}
}  // namespace

ScriptInterpolator::ScriptInterpolator(const Script& s) : t_(s.times)
{
  const std::size_t n = t_.size();
  if (n < 2)
    throw std::invalid_argument("script needs at least 2 knots");
  if (s.positions.size() != n)
    throw std::invalid_argument("positions and times differ in length");
  for (std::size_t i = 1; i < n; ++i)
    if (!(t_[i] > t_[i - 1]))
      throw std::invalid_argument("script times must strictly increase");
  const bool has_v = !s.velocities.empty(), has_a = !s.accelerations.empty();
  c_.resize(n - 1);
  for (int j = 0; j < 2; ++j)
  {
    std::vector<double> p(n), v(n, 0.0), a(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      p[i] = s.positions[i].at(j);
    if (has_v)
    {
      for (std::size_t i = 0; i < n; ++i)
        v[i] = s.velocities.at(i).at(j);
      if (has_a)
      {
        for (std::size_t i = 0; i < n; ++i)
          a[i] = s.accelerations.at(i).at(j);
      }
      else
      {
        for (std::size_t i = 0; i < n; ++i)
        {
          const std::size_t lo = i == 0 ? 0 : i - 1, hi = i == n - 1 ? n - 1 : i + 1;
          a[i] = (v[hi] - v[lo]) / (t_[hi] - t_[lo]);
        }
      }
      for (std::size_t i = 0; i + 1 < n; ++i)
        c_[i][j] = quinticHermite(p[i], v[i], a[i], p[i + 1], v[i + 1], a[i + 1], t_[i + 1] - t_[i]);
    }
    else
    {
      const std::vector<double> m = clampedSplineM(t_, p);
      for (std::size_t i = 0; i + 1 < n; ++i)
      {
        const double h = t_[i + 1] - t_[i];
        c_[i][j] = { { p[i], (p[i + 1] - p[i]) / h - h * (2 * m[i] + m[i + 1]) / 6.0, m[i] / 2.0,
                       (m[i + 1] - m[i]) / (6.0 * h), 0.0, 0.0 } };
      }
    }
  }
}

std::size_t ScriptInterpolator::segmentAt(double t) const
{
  const std::size_t nseg = c_.size();
  std::size_t i = std::min(cursor_, nseg - 1);
  // fast path: same or next segment (time moves forward in the loop)
  if (t >= t_[i] && t < t_[i + 1])
    return i;
  if (i + 1 < nseg && t >= t_[i + 1] && t < t_[i + 2])
    return i + 1;
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  return std::min(k, nseg - 1);
}

Reference ScriptInterpolator::evaluate(double t) const
{
  Reference r;
  if (c_.empty())
    return r;
  if (t < t_.front())
  {
    for (int j = 0; j < 2; ++j)
      r.q[j] = c_.front()[j][0];
    return r;
  }
  if (t >= t_.back())
  {
    const auto& c = c_.back();
    const double h = t_.back() - t_[t_.size() - 2];
    for (int j = 0; j < 2; ++j)
    {
      const auto& k = c[j];
      r.q[j] = k[0] + h * (k[1] + h * (k[2] + h * (k[3] + h * (k[4] + h * k[5]))));
    }
    return r;
  }
  const std::size_t i = segmentAt(t);
  cursor_ = i;
  const double x = t - t_[i];
  for (int j = 0; j < 2; ++j)
  {
    const auto& k = c_[i][j];
    r.q[j] = k[0] + x * (k[1] + x * (k[2] + x * (k[3] + x * (k[4] + x * k[5]))));
    r.qd[j] = k[1] + x * (2 * k[2] + x * (3 * k[3] + x * (4 * k[4] + x * 5 * k[5])));
    r.qdd[j] = 2 * k[2] + x * (6 * k[3] + x * (12 * k[4] + x * 20 * k[5]));
  }
  return r;
}

}  // namespace skater_driver
