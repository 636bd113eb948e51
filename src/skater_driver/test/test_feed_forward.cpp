// The rig's equivalent control (feed_forward.h) against the Lagrange equations of
// skater_description::RigDynamics solved as one linear system: M q'' + c = (0, tau_1, tau_2) in
// q = (psi3, psi1, psi2) with the arms' accelerations given and (psi3'', tau_1, tau_2) unknown
// (LU, not the free joint's row eliminated by hand as armTorques does); the reduced inertia is the
// Schur complement M_ii - M_i0^2 / M_00. At random shapes, velocities and references, with
// qdd_r = qdd_d + lambda (qd_d - qd) per arm; still_tau = the torque with arm j held still. (The
// dynamics themselves are checked in skater_description against finite differences.)
#include "skater_driver/feed_forward.h"

#include <gtest/gtest.h>
#include <skater_description/planar_model.h>

#include <Eigen/LU>
#include <limits>
#include <random>

using namespace skater_driver;
using skater_description::Mat3;
using skater_description::Vec3;

namespace
{
/// The arm torques for arm accelerations a at (q, qd): solve for (psi3'', tau_1, tau_2).
Eigen::Vector2d solve(const skater_description::RigDynamics& dyn, const Vec3& q, const Vec3& qd,
                      const Eigen::Vector2d& a)
{
  const Mat3 M = dyn.massMatrix(q);
  const Vec3 c = dyn.coriolis(q, qd);
  Mat3 A = Mat3::Zero();
  A.col(0) = M.col(0);
  A(1, 1) = -1.0;
  A(2, 2) = -1.0;
  const Vec3 b = -c - M.col(1) * a(0) - M.col(2) * a(1);
  const Vec3 x = A.lu().solve(b);
  return Eigen::Vector2d(x(1), x(2));
}
}  // namespace

TEST(FeedForward, IsTheRigsEquivalentControlWithTheFreeJointEliminated)
{
  const skater_description::Rig rig = skater_description::loadRig(SKATER_URDF);
  const skater_description::RigDynamics dyn(rig, skater_description::InertiaMode::kPinned, 2.4e-6);
  std::array<SlidingModeGains, 2> g;
  g[0].lambda = 20.0;
  g[1].lambda = 35.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> shape(1.0, 5.2), vel(-3.0, 3.0), acc(-40.0, 40.0);
  for (int n = 0; n < 50; ++n)
  {
    const std::array<double, 2> q{ { shape(rng), shape(rng) } }, qd{ { vel(rng), vel(rng) } };
    const double psi3 = vel(rng), psi3_dot = vel(rng);
    Reference r;
    r.q = { { shape(rng), shape(rng) } };
    r.qd = { { vel(rng), vel(rng) } };
    r.qdd = { { acc(rng), acc(rng) } };
    const FeedForward f = rigFeedForward(dyn, g, r, q, qd, psi3, psi3_dot);
    const Vec3 q3(psi3, q[0], q[1]), qd3(psi3_dot, qd[0], qd[1]);
    const Eigen::Vector2d a(r.qdd[0] + g[0].lambda * (r.qd[0] - qd[0]), r.qdd[1] + g[1].lambda * (r.qd[1] - qd[1]));
    const Eigen::Vector2d tau = solve(dyn, q3, qd3, a);
    const Mat3 M = dyn.massMatrix(q3);
    // two ways of rounding the same sums: a few tens of eps of the size of their terms
    const double eps = std::numeric_limits<double>::epsilon();
    const double scale = M.cwiseAbs().maxCoeff() * (a.cwiseAbs().sum() + 1.0) + dyn.coriolis(q3, qd3).cwiseAbs().sum();
    for (int j = 0; j < 2; ++j)
    {
      EXPECT_NEAR(f.tau_eq[j], tau(j), 64 * eps * scale) << "sample " << n << " arm " << j;
      EXPECT_NEAR(f.inertia[j], M(j + 1, j + 1) - M(j + 1, 0) * M(0, j + 1) / M(0, 0),
                  64 * eps * M.cwiseAbs().maxCoeff());
      // held still: its own velocity and acceleration zero, the other arm on its reference
      Vec3 still_v = qd3;
      still_v(j + 1) = 0.0;
      Eigen::Vector2d still_a(r.qdd[0], r.qdd[1]);
      still_a(j) = 0.0;
      const double ts = solve(dyn, q3, still_v, still_a)(j);
      EXPECT_NEAR(f.still_tau[j], ts, 64 * eps * scale) << "sample " << n << " arm " << j;
    }
  }
}
