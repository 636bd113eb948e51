// Physics core against independent computations: conservation of angular momentum and energy by
// the variational integrator, Mq(q) against finite differences of the kinetic energy of the
// URDF's bodies, and the prescribed-loop phase against an adaptive quadrature of Prop. 2.
#include <gtest/gtest.h>

#include "skater_sim/physics.h"

#include <cmath>
#include <functional>

namespace sd = skater_description;
using skater_sim::Lagrangian;
using skater_sim::Mat3;
using skater_sim::Physics;
using skater_sim::PhysicsConfig;
using skater_sim::Vec3;

namespace
{
const sd::Rig& rig()
{
  static const sd::Rig r = sd::loadRig(SKATER_URDF);
  return r;
}

Eigen::Vector2d rot(double a, const Eigen::Vector2d& v)
{
  return Eigen::Vector2d(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
}

/// Kinetic energy from the bodies' geometry (not from the k_ij): pinned about the pivot, or
/// relative to the system's centre of mass (free, zero linear momentum); body velocities by
/// central differences of the body positions; rotors (inertia jr) turn with their arms.
double geometricKinetic(const sd::Rig& r, bool free, double jr, const Vec3& q, const Vec3& qd)
{
  auto positions = [&](const Vec3& x, Eigen::Vector2d pos[3], double th[3]) {
    th[0] = x(0) + x(1);
    th[1] = x(0);
    th[2] = x(0) + x(2);
    pos[1] = rot(th[1], r.middle.com);
    pos[0] = rot(th[1], r.arm1.pivot) + rot(th[0], r.arm1.com);
    pos[2] = rot(th[1], r.arm2.pivot) + rot(th[2], r.arm2.com);
    if (free)
    {
      const double m = r.totalMass();
      const Eigen::Vector2d c = (r.arm1.mass * pos[0] + r.middle.mass * pos[1] + r.arm2.mass * pos[2]) / m;
      for (int i = 0; i < 3; ++i)
        pos[i] -= c;
    }
  };
  const double eps = 1e-6;
  Eigen::Vector2d pp[3], pm[3];
  double tp[3], tm[3];
  positions(q + eps * qd, pp, tp);
  positions(q - eps * qd, pm, tm);
  const sd::PlanarBody* b[3] = { &r.arm1, &r.middle, &r.arm2 };
  double t = 0;
  for (int i = 0; i < 3; ++i)
  {
    const Eigen::Vector2d v = (pp[i] - pm[i]) / (2 * eps);
    const double w = (tp[i] - tm[i]) / (2 * eps);
    const double izz = b[i]->izz + (i == 1 ? -2 * jr : jr);
    t += 0.5 * b[i]->mass * v.squaredNorm() + 0.5 * izz * w * w;
  }
  return t;
}

/// Adaptive Simpson quadrature of f on [a, b] to absolute tolerance tol.
double adaptiveSimpson(const std::function<double(double)>& f, double a, double b, double tol)
{
  std::function<double(double, double, double, double, double, double, double, int)> rec =
      [&](double a0, double b0, double fa, double fm, double fb, double whole, double eps, int depth) {
        const double m = 0.5 * (a0 + b0), lm = 0.5 * (a0 + m), rm = 0.5 * (m + b0);
        const double flm = f(lm), frm = f(rm);
        const double left = (m - a0) / 6 * (fa + 4 * flm + fm), right = (b0 - m) / 6 * (fm + 4 * frm + fb);
        if (depth <= 0 || std::abs(left + right - whole) <= 15 * eps)
          return left + right + (left + right - whole) / 15;
        return rec(a0, m, fa, flm, fm, left, eps / 2, depth - 1) + rec(m, b0, fm, frm, fb, right, eps / 2, depth - 1);
      };
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return rec(a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), tol, 50);
}

}  // namespace

TEST(Physics, MassMatrixMatchesFiniteDifferencesOfKineticEnergy)
{
  for (bool free : { false, true })
  {
    PhysicsConfig cfg = skater_sim::rigConfig(rig());
    cfg.inertia = free ? sd::InertiaMode::kFree : sd::InertiaMode::kPinned;
    const Lagrangian dyn(rig(), cfg);
    for (const Vec3& q : { Vec3(0.0, 1.0, 2.0), Vec3(0.7, 3.0, 5.0), Vec3(-2.0, 4.4, 1.3) })
    {
      const Mat3 M = dyn.massMatrix(q);
      Mat3 Mfd;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
        {
          // polarisation of the quadratic form T(qd) = 1/2 qd' M qd
          const Vec3 ei = Vec3::Unit(i), ej = Vec3::Unit(j);
          const double jr = cfg.motor.rotor_inertia;
          Mfd(i, j) = geometricKinetic(rig(), free, jr, q, ei + ej) - geometricKinetic(rig(), free, jr, q, ei) -
                      geometricKinetic(rig(), free, jr, q, ej);
        }
      EXPECT_LT((M - Mfd).cwiseAbs().maxCoeff(), 1e-9 * M.cwiseAbs().maxCoeff())
          << (free ? "free" : "pinned") << " q = " << q.transpose() << "\nM =\n"
          << M << "\nFD =\n"
          << Mfd;
      // and the derivatives used by Newton against differences of M
      sd::DynamicsData dd;
      dyn.kinetic().compute(q, dd, true);
      const auto& dm = dd.dm;
      const auto& ddm = dd.ddm;
      const double h = 1e-6;
      for (int j = 0; j < 3; ++j)
      {
        const Mat3 fd = (dyn.massMatrix(q + h * Vec3::Unit(j)) - dyn.massMatrix(q - h * Vec3::Unit(j))) / (2 * h);
        EXPECT_LT((fd - dm[j]).cwiseAbs().maxCoeff(), 1e-9);
        sd::DynamicsData dp, dmn;
        dyn.kinetic().compute(q + h * Vec3::Unit(j), dp, false);
        dyn.kinetic().compute(q - h * Vec3::Unit(j), dmn, false);
        for (int k = 0; k < 3; ++k)
          EXPECT_LT(((dp.dm[k] - dmn.dm[k]) / (2 * h) - ddm[k][j]).cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(Physics, PotentialGradientMatchesFiniteDifferences)
{
  PhysicsConfig cfg = skater_sim::rigConfig(rig());
  cfg.free_joint.tilt_angle = 0.05;
  cfg.free_joint.tilt_direction = 0.7;
  cfg.free_joint.tether_stiffness = 1e-3;
  const Lagrangian dyn(rig(), cfg);
  for (const Vec3& q : { Vec3(0.3, 1.0, 2.0), Vec3(2.0, 0.5, 5.5), Vec3(-1.0, 5.6, 0.6) })
  {
    Vec3 g;
    Mat3 H;
    dyn.potentialDerivatives(q, g, H);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j)
    {
      const Vec3 e = h * Vec3::Unit(j);
      EXPECT_NEAR((dyn.potential(q + e) - dyn.potential(q - e)) / (2 * h), g(j), 1e-7 * (1 + std::abs(g(j))));
      Vec3 gp, gm;
      Mat3 tmp;
      dyn.potentialDerivatives(q + e, gp, tmp);
      dyn.potentialDerivatives(q - e, gm, tmp);
      EXPECT_LT(((gp - gm) / (2 * h) - H.col(j)).cwiseAbs().maxCoeff(), 1e-6 * (1 + H.cwiseAbs().maxCoeff()));
    }
  }
}

// Memo-ideal, motors off, stops off (the arms swing round freely): a million substeps.
// order 4 (triple jump of the midpoint rule) at the minimum 4 substeps/cycle meets the bounds;
// the default order 2 is bounded too (error O(h^2), about 3e-8 here), checked at 1e-7.
void conservation(sd::InertiaMode mode, int order, double energy_bound)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  cfg.inertia = mode;
  cfg.stops.enabled = false;
  cfg.substeps = 4;
  cfg.order = order;
  Physics sim(rig(), cfg);
  sim.setMotorsEnabled(false);
  sim.reset(Vec3(0.3, 2.0, 4.0), Vec3(1.0, 3.0, -2.0));
  const double l0 = sim.angularMomentum(), e0 = sim.energy();
  ASSERT_GT(std::abs(l0), 1e-3);
  double dl = 0, de = 0;
  bool converged = true;
  const int cycles = 250000;  // x 4 substeps = 1e6 steps (100 s)
  for (int c = 0; c < cycles; ++c)
  {
    sim.stepCycle();
    converged = converged && sim.stats().converged;
    // momentum recomputed from the node velocity, not read back from the state
    const Vec3 qd = sim.velocity();
    const double l = (sim.dynamics().massMatrix(sim.state().q) * qd)(0);
    dl = std::max(dl, std::abs(l - l0) / std::abs(l0));
    de = std::max(de, std::abs(sim.energy() - e0) / e0);
  }
  EXPECT_TRUE(converged);
  EXPECT_LT(dl, 1e-12) << sd::toString(mode);
  EXPECT_LT(de, energy_bound) << sd::toString(mode);
  // the arms really swung: the shape travelled several radians
  EXPECT_GT(std::abs(sim.state().q(1) - 2.0), 1.0);
  std::printf("[ conservation %s order %d ] 1e6 steps of 100 us: max |dL|/L = %.3e, max |dE|/E = %.3e\n",
              sd::toString(mode).c_str(), order, dl, de);
}

TEST(Physics, ConservesAngularMomentumAndEnergyOverAMillionStepsPinned)
{
  conservation(sd::InertiaMode::kPinned, 4, 1e-8);
}

TEST(Physics, ConservesAngularMomentumAndEnergyOverAMillionStepsFree)
{
  conservation(sd::InertiaMode::kFree, 4, 1e-8);
}

TEST(Physics, DefaultOrderTwoConservesMomentumExactlyEnergyBounded)
{
  conservation(sd::InertiaMode::kPinned, 2, 1e-7);
}

// Prescribed loops (memo 3.3, step 3: u1 = k sin t, u2 = k cos t) about a centre inside the
// stops: Delta psi3 of the simulated rig against the line integral of Prop. 2 (eq. 2.5).
TEST(Physics, PrescribedLoopPhaseMatchesLineIntegral)
{
  PhysicsConfig cfg = skater_sim::memoIdealConfig(rig());
  const sd::KCoefficients k = sd::inertiaCoefficients(rig(), sd::InertiaMode::kPinned);
  const double c1 = M_PI / 2, c2 = 3 * M_PI / 2;
  double worst = 0;
  for (double amp : { 0.1, 0.3, 0.5, 0.7 })
  {
    auto traj = [=](double t, double& p1, double& p2) {
      p1 = c1 - amp * std::cos(t);
      p2 = c2 + amp * std::sin(t);
    };
    Physics sim(rig(), cfg);
    sim.reset(Vec3(0.0, c1 - amp, c2));
    sim.setArmTrajectory(traj);
    const double period = 2 * M_PI;
    const int cycles = int(std::round(period / cfg.cycle));
    ASSERT_NEAR(cycles * cfg.cycle, period, 0.5 * cfg.cycle);
    for (int c = 0; c < cycles; ++c)
      sim.stepCycle();
    const double t_end = sim.state().time;
    const double dpsi3 = sim.state().q(0);
    // independent: adaptive quadrature of b1 psi1' + b2 psi2' over [0, t_end]
    auto integrand = [&](double t) {
      const double p1 = c1 - amp * std::cos(t), p2 = c2 + amp * std::sin(t);
      const double u1 = amp * std::sin(t), u2 = amp * std::cos(t);
      const auto b = k.b(p1, p2);
      return b[0] * u1 + b[1] * u2;
    };
    const double ref = adaptiveSimpson(integrand, 0.0, t_end, 1e-13);
    const double err = std::abs(dpsi3 - ref);
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-6) << "amplitude " << amp << ": sim " << dpsi3 << " vs line integral " << ref;
    EXPECT_GT(std::abs(ref), 1e-4) << "a loop with no phase checks nothing";
    std::printf("[ phase ] amplitude %.2f rad: dpsi3 sim %.12f, line integral %.12f, error %.2e rad\n", amp, dpsi3, ref,
                err);
  }
  std::printf("[ phase ] worst error %.2e rad\n", worst);
}

TEST(Physics, ConfigValidationNamesTheKey)
{
  PhysicsConfig cfg = skater_sim::rigConfig(rig());
  cfg.substeps = 2;
  try
  {
    Physics sim(rig(), cfg);
    FAIL() << "accepted substeps = 2";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("'substeps' = 2"), std::string::npos) << e.what();
  }
  cfg = skater_sim::rigConfig(rig());
  cfg.free_joint.static_torque = 0.5 * cfg.free_joint.coulomb_torque;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = skater_sim::rigConfig(rig());
  cfg.motor.resistance = -1;
  try
  {
    cfg.validate();
    FAIL();
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("motor/resistance"), std::string::npos) << e.what();
  }
  EXPECT_THROW(skater_sim::configForMode("ideal", rig()), std::invalid_argument);
  // rig mode takes friction and damping from the URDF's free_joint <dynamics>
  const PhysicsConfig r = skater_sim::configForMode("rig", rig());
  EXPECT_EQ(r.free_joint.coulomb_torque, rig().free_joint.friction);
  EXPECT_EQ(r.free_joint.damping, rig().free_joint.damping);
  const PhysicsConfig m = skater_sim::configForMode("memo-ideal", rig());
  EXPECT_EQ(m.free_joint.coulomb_torque, 0.0);
  EXPECT_EQ(m.free_joint.tether_stiffness, 0.0);
  EXPECT_EQ(m.free_joint.tilt_angle, 0.0);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
