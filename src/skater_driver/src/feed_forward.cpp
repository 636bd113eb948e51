// The rig's equivalent control (feed_forward.h).
#include "skater_driver/feed_forward.h"

#include <Eigen/Core>

namespace skater_driver
{
using skater_description::Vec3;

FeedForward rigFeedForward(const skater_description::RigDynamics& dyn, const std::array<SlidingModeGains, 2>& gains,
                           const Reference& r, const std::array<double, 2>& q, const std::array<double, 2>& qd,
                           double psi3, double psi3_dot)
{
  FeedForward f;
  Eigen::Vector2d qdd_r;
  for (int j = 0; j < 2; ++j)
    qdd_r(j) = r.qdd[j] + gains[j].lambda * (r.qd[j] - qd[j]);
  Eigen::Vector2d red;
  const Vec3 q3(psi3, q[0], q[1]), qd3(psi3_dot, qd[0], qd[1]);  // (psi3, psi1, psi2)
  const Eigen::Vector2d tau_eq = dyn.armTorques(q3, qd3, qdd_r, 0.0, &red);
  // what arm j needs to stay still while the other follows its reference (the body's and the
  // other arm's reaction)
  for (int j = 0; j < 2; ++j)
  {
    Eigen::Vector2d a(r.qdd[0], r.qdd[1]);
    a(j) = 0.0;
    f.still_tau[j] = dyn.armTorques(q3, Vec3(psi3_dot, j == 0 ? 0.0 : qd[0], j == 1 ? 0.0 : qd[1]), a, 0.0)(j);
    f.tau_eq[j] = tau_eq(j);
    f.inertia[j] = red(j);
  }
  return f;
}

}  // namespace skater_driver
