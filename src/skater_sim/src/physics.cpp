// Lagrangian dynamics and variational midpoint integrator of the planar skater (physics.h has the
// equations; doc/sim.md the derivation and every assumed parameter).
#include "skater_sim/physics.h"

#include <skater_can/protocol.h>

#include <Eigen/Dense>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace skater_sim
{
namespace sd = skater_description;

namespace
{
std::string num(double v)
{
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

void check(bool ok, const std::string& key, double value, const std::string& range)
{
  if (!ok)
    throw std::invalid_argument("parameter '" + key + "' = " + num(value) + " is out of range; allowed " + range);
}

bool finite(double v)
{
  return std::isfinite(v);
}

double sign(double x)
{
  return (x > 0) - (x < 0);
}

// a value against its range in skater_description/config/rig_physics.yaml (the one home of the
// free-joint, rotor and gravity ranges); lower: a further lower bound named by the range's at_least
void checkRange(const char* key, double v, double lower = -HUGE_VAL)
{
  sd::rig_physics::check(key, v, key, lower);
}
}  // namespace

void PhysicsConfig::validate() const
{
  const auto& f = free_joint;
  checkRange("free_joint/coulomb_torque", f.coulomb_torque);
  checkRange("free_joint/static_torque", f.static_torque, f.coulomb_torque);
  checkRange("free_joint/stick_velocity", f.stick_velocity);
  checkRange("free_joint/damping", f.damping);
  checkRange("free_joint/tether_stiffness", f.tether_stiffness);
  checkRange("free_joint/tether_neutral", f.tether_neutral);
  checkRange("free_joint/tilt_angle", f.tilt_angle);
  checkRange("free_joint/tilt_direction", f.tilt_direction);
  checkRange("motor/rotor_inertia", motor.rotor_inertia);
  check(finite(stops.stiffness) && stops.stiffness > 0 && stops.stiffness <= 1e6, "stops/stiffness", stops.stiffness,
        "(0, 1e6] N m/rad");
  check(finite(stops.damping) && stops.damping >= 0 && stops.damping <= 1000, "stops/damping", stops.damping,
        "[0, 1000] N m s/rad");
  motor.validate("motor/");
  check(substeps >= 4 && substeps <= 1000, "substeps", substeps, "[4, 1000] per cycle");
  check(order == 2 || order == 4, "order", order, "2 or 4");
  check(finite(cycle) && cycle > 0 && cycle <= 0.1, "cycle", cycle, "(0, 0.1] s");
  checkRange("gravity", gravity);
  check(finite(newton_tol) && newton_tol > 0 && newton_tol <= 1e-6, "newton_tol", newton_tol, "(0, 1e-6]");
  check(newton_max_iter >= 2 && newton_max_iter <= 100, "newton_max_iter", newton_max_iter, "[2, 100]");
}

PhysicsConfig memoIdealConfig(const sd::Rig& /*rig*/)
{
  PhysicsConfig c;
  c.motor.rotor_inertia = 0.0;  // the memo's k_ij carry no rotor
  return c;
}

PhysicsConfig rigConfig(const sd::Rig& rig)
{
  PhysicsConfig c;
  c.free_joint.coulomb_torque = rig.free_joint.friction;  // URDF <dynamics friction>
  c.free_joint.damping = rig.free_joint.damping;          // URDF <dynamics damping>
  // the rest: skater_description/config/rig_physics.yaml (assumptions; doc/sim.md gives each source)
  namespace rp = sd::rig_physics;
  c.free_joint.static_torque = rp::value("free_joint/static_ratio") * rig.free_joint.friction;
  c.free_joint.stick_velocity = rp::value("free_joint/stick_velocity");
  c.free_joint.tether_stiffness = rp::value("free_joint/tether_stiffness");
  c.free_joint.tether_neutral = rp::value("free_joint/tether_neutral");
  c.free_joint.tilt_angle = rp::value("free_joint/tilt_angle");
  c.free_joint.tilt_direction = rp::value("free_joint/tilt_direction");
  c.motor.rotor_inertia = rp::value("motor/rotor_inertia");
  c.gravity = rp::value("gravity");
  return c;
}

PhysicsConfig configForMode(const std::string& mode, const sd::Rig& rig)
{
  if (mode == "memo-ideal")
    return memoIdealConfig(rig);
  if (mode == "rig")
    return rigConfig(rig);
  throw std::invalid_argument("mode '" + mode + "' unknown; allowed 'memo-ideal' or 'rig'");
}

// ----------------------------------------------------------------------------------------------

Lagrangian::Lagrangian(const sd::Rig& rig, const PhysicsConfig& cfg)
  : cfg_((cfg.validate(), cfg)), t_(rig, cfg.inertia, cfg.motor.rotor_inertia)
{
}

double Lagrangian::stopPotential(const Vec3& q) const
{
  if (!cfg_.stops.enabled)
    return 0.0;
  double v = 0.0;
  for (int i = 0; i < 2; ++i)
  {
    const double x = q(i + 1);
    const double pen = x < lower(i) ? lower(i) - x : (x > upper(i) ? x - upper(i) : 0.0);
    v += 0.5 * cfg_.stops.stiffness * pen * pen;
  }
  return v;
}

double Lagrangian::potential(const Vec3& q) const
{
  const auto& f = cfg_.free_joint;
  const double w = q(0) - f.tether_neutral;
  double v = 0.5 * f.tether_stiffness * w * w;
  if (f.tilt_angle > 0 && cfg_.inertia == sd::InertiaMode::kPinned)
  {
    // V = -g sin(alpha) sum_i m_i x_i . d, d = downhill direction; sum m_i x_i = sum s_i e(theta_i)
    const double th[3] = { q(0) + q(1), q(0), q(0) + q(2) };
    const double gs = cfg_.gravity * std::sin(f.tilt_angle);
    for (int i = 0; i < 3; ++i)
      v -= gs * comWeights()(i) * std::cos(th[i] - f.tilt_direction);
  }
  return v + stopPotential(q);
}

void Lagrangian::potentialDerivatives(const Vec3& q, Vec3& grad, Mat3& hess) const
{
  const auto& f = cfg_.free_joint;
  grad.setZero();
  hess.setZero();
  grad(0) = f.tether_stiffness * (q(0) - f.tether_neutral);
  hess(0, 0) = f.tether_stiffness;
  if (f.tilt_angle > 0 && cfg_.inertia == sd::InertiaMode::kPinned)
  {
    const double th[3] = { q(0) + q(1), q(0), q(0) + q(2) };
    const double gs = cfg_.gravity * std::sin(f.tilt_angle);
    Vec3 gt;
    Mat3 ht = Mat3::Zero();
    for (int i = 0; i < 3; ++i)
    {
      gt(i) = gs * comWeights()(i) * std::sin(th[i] - f.tilt_direction);
      ht(i, i) = gs * comWeights()(i) * std::cos(th[i] - f.tilt_direction);
    }
    const Mat3 S = sd::shapeSelection();
    grad += S.transpose() * gt;
    hess += S.transpose() * ht * S;
  }
  if (cfg_.stops.enabled)
  {
    for (int i = 0; i < 2; ++i)
    {
      const double x = q(i + 1);
      if (x < lower(i))
      {
        grad(i + 1) += -cfg_.stops.stiffness * (lower(i) - x);
        hess(i + 1, i + 1) += cfg_.stops.stiffness;
      }
      else if (x > upper(i))
      {
        grad(i + 1) += cfg_.stops.stiffness * (x - upper(i));
        hess(i + 1, i + 1) += cfg_.stops.stiffness;
      }
    }
  }
}

double Lagrangian::energy(const State& s) const
{
  const Vec3 qd = velocity(s.q, s.p);
  return 0.5 * qd.dot(s.p) + potential(s.q);
}

// ----------------------------------------------------------------------------------------------

Physics::Physics(const sd::Rig& rig, const PhysicsConfig& cfg) : dyn_(rig, cfg)
{
  motors_enabled_ = cfg.motors_enabled_default;
  reset(Vec3(0.0, 0.5 * (dyn_.lower(0) + dyn_.upper(0)), 0.5 * (dyn_.lower(1) + dyn_.upper(1))));
}

void Physics::reset(const Vec3& q, const Vec3& qd)
{
  state_ = State();
  state_.q = q;
  state_.p = dyn_.massMatrix(q) * qd;
  state_.stuck = false;
  q_comp_.setZero();
  cycle_friction_impulse_ = 0.0;
}

void Physics::setConfig(const PhysicsConfig& cfg)
{
  cfg.validate();
  const State keep = state_;
  const Vec3 qd = velocity();
  dyn_ = Lagrangian(dyn_.rig(), cfg);
  state_ = keep;
  state_.p = dyn_.massMatrix(state_.q) * qd;  // same velocities under the new inertia
  setDacCounts(0, dac_counts_[0]);
  setDacCounts(1, dac_counts_[1]);
}

void Physics::setDacCounts(int i, int counts)
{
  if (i < 0 || i > 1)
    return;
  const auto& m = dyn_.config().motor;
  counts = std::max<int>(skater_can::kSetpointMin, std::min<int>(skater_can::kSetpointMax, counts));
  dac_counts_[i] = counts;
  const double v_dac = counts * skater_can::kDacVoltsPerCount;
  motor_voltage_[i] = std::max(-m.supply_voltage, std::min(m.supply_voltage, m.amp_gain * v_dac));
}

void Physics::setMotorsEnabled(bool on)
{
  motors_enabled_ = on;
}

void Physics::setArmTrajectory(ArmTrajectory traj)
{
  arm_traj_ = std::move(traj);
  if (arm_traj_)
  {
    double p1, p2;
    arm_traj_(state_.time, p1, p2);
    state_.q(1) = p1;
    state_.q(2) = p2;
  }
}

void Physics::forces(const Vec3& qb, const Vec3& v, double /*h*/, double friction_dir, Vec3& f, Mat3& df) const
{
  const auto& c = dyn_.config();
  f.setZero();
  df.setZero();
  f(0) = -c.free_joint.damping * v(0) + external_torque_ - c.free_joint.coulomb_torque * friction_dir;
  df(0, 0) = -c.free_joint.damping;
  if (motors_enabled_)
  {
    const auto& m = c.motor;
    const double g = m.torque_constant / m.resistance;
    for (int i = 0; i < 2; ++i)
    {
      // quasi-static current (electrical time constant L/R << cycle): i = (V - K_e psi') / R
      const double tau = g * (motor_voltage_[i] - m.back_emf * v(i + 1));
      f(i + 1) += tau;
      df(i + 1, i + 1) += -g * m.back_emf;
      motor_torque_[i] = tau;
    }
  }
  else
  {
    motor_torque_[0] = motor_torque_[1] = 0.0;
  }
  if (c.stops.enabled)
  {
    for (int i = 0; i < 2; ++i)
    {
      const double x = qb(i + 1);
      const double k = c.stops.stiffness, cd = c.stops.damping;
      if (x < dyn_.lower(i))
      {
        const double spring = k * (dyn_.lower(i) - x);  // pushes +
        double fd = -cd * v(i + 1);
        if (spring + fd < 0)
          fd = -spring;  // a stop never pulls
        else
          df(i + 1, i + 1) += -cd;
        f(i + 1) += fd;
      }
      else if (x > dyn_.upper(i))
      {
        const double spring = -k * (x - dyn_.upper(i));  // pushes -
        double fd = -cd * v(i + 1);
        if (spring + fd > 0)
          fd = -spring;
        else
          df(i + 1, i + 1) += -cd;
        f(i + 1) += fd;
      }
    }
  }
}

void Physics::residual(double h, const Vec3& q0, const Vec3& p0, const Vec3& d, double friction_dir, Vec3& r, Mat3* jac,
                       Vec3* p1) const
{
  // unknown is the increment d = q1 - q0: v = d / h keeps full relative precision even after
  // hundreds of turns of psi3 (q1 - q0 of two large angles would lose ~1e-10 of v per step)
  const Vec3 qb = q0 + 0.5 * d;
  const Vec3 v = d / h;
  sd::DynamicsData dd;
  dyn_.kinetic().compute(qb, dd, jac != nullptr);
  const Mat3& M = dd.m;
  const std::array<Mat3, 3>& dm = dd.dm;
  const std::array<std::array<Mat3, 3>, 3>& ddm = dd.ddm;
  Vec3 g, dmv[3];
  for (int j = 0; j < 3; ++j)
  {
    dmv[j] = dm[j] * v;
    g(j) = v.dot(dmv[j]);
  }
  Vec3 gv;
  Mat3 hv;
  dyn_.potentialDerivatives(qb, gv, hv);
  Vec3 f;
  Mat3 df;
  forces(qb, v, h, friction_dir, f, df);
  const Vec3 common = 0.25 * h * g - 0.5 * h * gv + 0.5 * h * f;
  const Vec3 mv = M * v;
  r = p0 + common - mv;  // p0 + D1 L_d + h/2 F
  // p1 = D2 L_d + h/2 F = p0 + (D1 + D2) L_d + h F - r; the solver residual r is dropped, so a
  // cyclic coordinate's momentum changes by exactly its forcing (bit-exact Noether):
  if (p1)
    *p1 = p0 + 2.0 * common;
  if (jac)
  {
    Mat3& J = *jac;
    J = -M / h - 0.25 * h * hv + 0.5 * df;
    for (int j = 0; j < 3; ++j)
    {
      J.col(j) -= 0.5 * dmv[j];
      J.row(j) += 0.5 * dmv[j].transpose();
      for (int k = 0; k < 3; ++k)
        J(j, k) += 0.125 * h * v.dot(ddm[j][k] * v);
    }
  }
}

bool Physics::solve(double h, const Vec3& q0, const Vec3& p0, const bool fixed[3], const Vec3& d_fixed,
                    double friction_dir, Vec3& d, Vec3& p1, Vec3& reaction, int& iters) const
{
  // initial guess: explicit Euler on the node velocity
  d = h * dyn_.velocity(q0, p0);
  for (int i = 0; i < 3; ++i)
    if (fixed[i])
      d(i) = d_fixed(i);
  Vec3 r, r_full, p1_it;
  Mat3 J, J_full;
  const auto& c = dyn_.config();
  bool ok = false, done_exact = false;
  iters = 0;
  reaction.setZero();
  for (int it = 0; it < c.newton_max_iter; ++it)
  {
    residual(h, q0, p0, d, friction_dir, r, &J, &p1_it);
    r_full = r;
    J_full = J;
    for (int i = 0; i < 3; ++i)
      if (fixed[i])
      {
        J.row(i).setZero();
        J(i, i) = 1.0;
        r(i) = 0.0;
      }
    const Vec3 dq = -J.partialPivLu().solve(r);
    d += dq;
    ++iters;
    if (!dq.allFinite())
      break;
    const double size = 1e-9 + d.cwiseAbs().maxCoeff();
    if (dq.cwiseAbs().maxCoeff() <= c.newton_tol * size)
    {
      ok = true;
      if (dq.cwiseAbs().maxCoeff() > 1e-15 * size)
        break;  // evaluate the momentum at the final increment below
      // the last update is at round-off level: the momentum and the residual follow from the
      // last evaluation to first order (saves one residual evaluation per step)
      done_exact = true;
      p1 = p1_it;
      const Vec3 r_end = r_full + J_full * dq;
      for (int i = 0; i < 3; ++i)
        if (fixed[i])
          reaction(i) = -r_end(i);  // constraint impulse that closes the residual on a fixed coordinate
      break;
    }
  }
  if (!done_exact)
  {
    residual(h, q0, p0, d, friction_dir, r, nullptr, &p1);
    for (int i = 0; i < 3; ++i)
      if (fixed[i])
        reaction(i) = -r(i);
  }
  p1 += reaction;
  return ok && d.allFinite();
}

void Physics::stepMidpoint(double h)
{
  const Vec3 q0 = state_.q, p0 = state_.p;
  bool fixed[3] = { false, false, false };
  Vec3 q1_fixed = Vec3::Zero();  // prescribed increments
  if (arm_traj_)
  {
    fixed[1] = fixed[2] = true;
    double a1, a2;
    arm_traj_(state_.time + h, a1, a2);
    q1_fixed(1) = a1 - q0(1);
    q1_fixed(2) = a2 - q0(2);
  }
  const auto& fj = dyn_.config().free_joint;
  const bool friction = fj.static_torque > 0 || fj.coulomb_torque > 0;
  Vec3 q1, p1, reaction;
  int iters = 0;
  bool ok = true;
  const double habs = std::abs(h);
  if (!friction)
  {
    ok = solve(h, q0, p0, fixed, q1_fixed, 0.0, q1, p1, reaction, iters);
    state_.stuck = false;
  }
  else
  {
    const double v_node = dyn_.velocity(q0, p0)(0);
    bool done = false;
    bool tried_stick = false;
    double dir = sign(v_node);
    auto tryStick = [&]() {
      tried_stick = true;
      bool fs[3] = { true, fixed[1], fixed[2] };
      Vec3 qf = q1_fixed;
      qf(0) = 0.0;
      int it = 0;
      ok = solve(h, q0, p0, fs, qf, 0.0, q1, p1, reaction, it);
      iters = std::max(iters, it);
      const double lambda = reaction(0);
      if (std::abs(lambda) <= habs * fj.static_torque)
      {
        state_.stuck = true;
        cycle_friction_impulse_ += lambda;
        done = true;
      }
      else
      {
        dir = -sign(lambda);  // it breaks away in the direction the net torque pushes
      }
    };
    if (state_.stuck || std::abs(v_node) < fj.stick_velocity)
      tryStick();
    if (!done)
    {
      int it = 0;
      ok = solve(h, q0, p0, fixed, q1_fixed, dir, q1, p1, reaction, it);
      iters = std::max(iters, it);
      const double v = q1(0) / h;
      if (dir != 0.0 && v * dir < 0 && !tried_stick)
      {
        tryStick();  // kinetic friction would reverse the motion: it stops within this step
        if (!done)
        {
          ok = solve(h, q0, p0, fixed, q1_fixed, dir, q1, p1, reaction, it);
          iters = std::max(iters, it);
        }
      }
      if (!done)
      {
        state_.stuck = false;
        cycle_friction_impulse_ += -fj.coulomb_torque * dir * h;
      }
    }
  }
  stats_.newton_iterations = std::max(stats_.newton_iterations, iters);
  stats_.converged = stats_.converged && ok;
  // compensated (Kahan) sum: q carries hundreds of radians, the increments are ~1e-4 rad
  for (int i = 0; i < 3; ++i)
  {
    if (fixed[i] && i > 0)
    {
      state_.q(i) = q0(i) + q1(i);
      q_comp_(i) = 0.0;
      continue;
    }
    const double y = q1(i) - q_comp_(i);
    const double t = state_.q(i) + y;
    q_comp_(i) = (t - state_.q(i)) - y;
    state_.q(i) = t;
  }
  state_.p = p1;
  state_.time += h;
  if (dyn_.config().inertia == sd::InertiaMode::kFree)
  {
    // the centre of mass decouples: uniform motion, plus gravity along a tilted plane
    const auto& f = dyn_.config().free_joint;
    const Eigen::Vector2d a = dyn_.config().gravity * std::sin(f.tilt_angle) *
                              Eigen::Vector2d(std::cos(f.tilt_direction), std::sin(f.tilt_direction));
    state_.com_pos += h * state_.com_vel + 0.5 * h * h * a;
    state_.com_vel += h * a;
  }
}

void Physics::step(double h)
{
  if (dyn_.config().order == 4)
  {
    // Yoshida triple jump: symmetric composition of the (symmetric, order 2) midpoint rule
    const double c = std::cbrt(2.0);
    const double g1 = 1.0 / (2.0 - c), g2 = -c / (2.0 - c);
    stepMidpoint(g1 * h);
    stepMidpoint(g2 * h);
    stepMidpoint(g1 * h);
  }
  else
  {
    stepMidpoint(h);
  }
}

void Physics::stepCycle()
{
  const auto& c = dyn_.config();
  stats_ = StepStats();
  cycle_friction_impulse_ = 0.0;
  const double h = c.cycle / c.substeps;
  for (int i = 0; i < c.substeps; ++i)
    step(h);
  stats_.friction_impulse = cycle_friction_impulse_;
}

}  // namespace skater_sim
