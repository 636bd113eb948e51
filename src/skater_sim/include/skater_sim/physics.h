// Lagrangian dynamics of the three-body planar skater and its variational integrator (ROS-free).
//
// Coordinates q = (psi3, psi1, psi2) (memo Prop. 2: psi3 = theta2, psi1 = theta1 - theta2,
// psi2 = theta3 - theta2), so theta = S q with S = [[1,1,0],[1,0,0],[1,0,1]] and
//   L(q, q') = 1/2 q'^T Mq(psi1, psi2) q' - V(q),   Mq = S^T M_theta S,
// M_theta from the k_ij of the URDF (pinned on the free joint by default, or free-floating with
// zero linear momentum: skater_description::inertiaCoefficients). Mq depends on the shape only,
// so psi3 is cyclic and p_psi3 = (Mq q')_0 = a1 psi1' + (a1+a2+a3) psi3' + a3 psi2' is the
// angular momentum about the pivot (Prop. 2 is p_psi3 = 0 solved for psi3').
//
// Forces: the DC motors between the middle body and each arm (generalized forces on psi1,
// psi2), the free joint's viscous damping, Karnopp stick-slip Coulomb friction and an optional
// external test torque (on psi3), the tether as a torsional spring on the total winding psi3 and
// the shaft tilt as gravity on the system's centre of mass (both in V), hard stops (stiff spring
// in V + damper, unilateral).
//
// Integrator: the discrete Lagrangian midpoint rule L_d(q0,q1) = h L((q0+q1)/2, (q1-q0)/h) with
// discrete Lagrange-d'Alembert forcing (h/2 F on each side), in position-momentum form:
//   p0 + D1 L_d(q0,q1) + h/2 F = 0  (solved for q1 by Newton),  p1 = D2 L_d(q0,q1) + h/2 F,
// the latter evaluated as p0 + (D1 + D2) L_d + h F (the solver residual dropped), so without
// psi3 forces p1_0 = p0_0 bit for bit (Noether for the discrete flow); the scheme is symplectic
// (energy error bounded, O(h^2); order 4 by the Yoshida triple-jump composition).
// Stick-slip: a stuck free joint is the constraint q1_0 = q0_0 with reaction impulse lambda; it
// holds while |lambda| <= h tau_static, else it slips with kinetic friction -tau_c sign(v).
#pragma once

#include <skater_can/protocol.h>
#include <skater_description/motor.h>
#include <skater_description/planar_model.h>
#include <skater_description/rig_dynamics.h>

#include <Eigen/Core>

#include <array>
#include <functional>
#include <string>

namespace skater_sim
{
using skater_description::Mat3;
using skater_description::Vec3;

/// Free joint (psi3) effects; all zero in memo-ideal mode.
struct FreeJointParams
{
  double coulomb_torque = 0.0;    ///< kinetic Coulomb friction [N m] (URDF <dynamics friction>)
  double static_torque = 0.0;     ///< break-away (stiction) torque [N m], >= coulomb_torque
  double stick_velocity = 1e-3;   ///< Karnopp window: |psi3'| below this may stick [rad/s]
  double damping = 0.0;           ///< viscous [N m s/rad] (URDF <dynamics damping>)
  double tether_stiffness = 0.0;  ///< torsional spring on the total winding [N m/rad]
  double tether_neutral = 0.0;    ///< winding angle of zero tether torque [rad]
  double tilt_angle = 0.0;        ///< shaft tilt from vertical [rad]
  double tilt_direction = 0.0;    ///< world azimuth of the downhill direction [rad]
};

/// Arm hard stops at the URDF joint limits.
struct StopParams
{
  bool enabled = true;
  double stiffness = 5e4;  ///< [N m/rad]: contact ~1900 rad/s on an arm (k11 ~ 0.014 kg m^2)
  double damping = 10.0;   ///< [N m s/rad] (damping ratio ~0.2), only in contact, never pulls
};

/// The motors' constants have one home: skater_description/motor.h (the DAC is the protocol's).
using skater_description::MotorParams;

/// Everything the physics needs besides the rig; validate() names the bad key.
struct PhysicsConfig
{
  skater_description::InertiaMode inertia = skater_description::InertiaMode::kPinned;
  FreeJointParams free_joint;
  StopParams stops;
  MotorParams motor;
  bool motors_enabled_default = false;
  int substeps = 4;                           ///< substeps per cycle (>= 4)
  int order = 2;                              ///< 2: midpoint rule, 4: triple-jump composition of it
  double cycle = skater_can::kCommandPeriod;  ///< control cycle [s] (memo 4.1: 2500 Hz; the protocol's)
  double gravity = skater_description::rig_physics::value("gravity");  ///< [m/s^2] (rig_physics.yaml)
  double newton_tol = 1e-12;                                           ///< Newton stops when |dq| <= tol |q1 - q0|
  int newton_max_iter = 30;

  /// @throw std::invalid_argument naming the key, the value and the allowed range.
  void validate() const;
};

/// "memo-ideal": no friction, tether or tilt; rotor inertia 0 (the memo's model).
PhysicsConfig memoIdealConfig(const skater_description::Rig& rig);
/// "rig": friction/damping from the URDF free_joint <dynamics>, tether, tilt, rotor inertia.
PhysicsConfig rigConfig(const skater_description::Rig& rig);
/// "memo-ideal" or "rig". @throw std::invalid_argument naming the value.
PhysicsConfig configForMode(const std::string& mode, const skater_description::Rig& rig);

/// Full state: coordinates, conjugate momenta, stick flag, free-mode centre of mass.
struct State
{
  Vec3 q = Vec3::Zero();  ///< (psi3, psi1, psi2) [rad], psi3 unwrapped (total winding)
  Vec3 p = Vec3::Zero();  ///< conjugate momenta [N m s]; p(0) = angular momentum about the pivot
  bool stuck = false;     ///< free joint in stiction
  Eigen::Vector2d com_pos = Eigen::Vector2d::Zero();  ///< free mode: system com [m]
  Eigen::Vector2d com_vel = Eigen::Vector2d::Zero();  ///< free mode: [m/s]
  double time = 0.0;                                  ///< [s]
};

/// Diagnostics of the last step.
struct StepStats
{
  int newton_iterations = 0;  ///< max over the substeps
  bool converged = true;
  double friction_impulse = 0.0;  ///< friction impulse over the last cycle [N m s]
};

/// Prescribed arm motion (test mode): fills psi1(t), psi2(t) [rad].
using ArmTrajectory = std::function<void(double t, double& psi1, double& psi2)>;

/// The rig's Lagrangian L = T - V: the kinetic energy is skater_description::RigDynamics (the
/// workspace's one mass matrix, rotor inertia included), the potential V = tether + tilt + hard
/// stops is the simulator's (constants only; no state).
class Lagrangian
{
public:
  /// @throw std::invalid_argument if the config is invalid (validate()).
  Lagrangian(const skater_description::Rig& rig, const PhysicsConfig& cfg);

  /// The kinetic part (mass matrix and its derivatives in q = (psi3, psi1, psi2)).
  const skater_description::RigDynamics& kinetic() const
  {
    return t_;
  }
  /// Mq(q) [kg m^2].
  Mat3 massMatrix(const Vec3& q) const
  {
    return t_.massMatrix(q);
  }
  /// Potential energy [J]: tether + tilt + hard-stop springs.
  double potential(const Vec3& q) const;
  /// Gradient and Hessian of the potential.
  void potentialDerivatives(const Vec3& q, Vec3& grad, Mat3& hess) const;
  /// Hard-stop spring part of the potential [J].
  double stopPotential(const Vec3& q) const;
  /// Velocity from momentum: q' = Mq^-1 p.
  Vec3 velocity(const Vec3& q, const Vec3& p) const
  {
    return t_.velocity(q, p);
  }
  /// Total energy T + V at a node [J].
  double energy(const State& s) const;

  const skater_description::KCoefficients& k() const
  {
    return t_.k();
  }
  const PhysicsConfig& config() const
  {
    return cfg_;
  }
  const skater_description::Rig& rig() const
  {
    return t_.rig();
  }
  /// Arm i (0 = arm1, 1 = arm2) lower/upper stop [rad].
  double lower(int i) const
  {
    return t_.limit(i).lower;
  }
  double upper(int i) const
  {
    return t_.limit(i).upper;
  }
  /// sum_i m_i x_i (world, pinned about the pivot) as (s1, s2, s3) weights on e(theta_i) [kg m].
  const Vec3& comWeights() const
  {
    return t_.comWeights();
  }

private:
  PhysicsConfig cfg_;
  skater_description::RigDynamics t_;
};

/// The rig in time: motors, friction, stops, integrator. Preallocated, no allocation in step().
class Physics
{
public:
  /// @throw std::invalid_argument on an invalid config.
  Physics(const skater_description::Rig& rig, const PhysicsConfig& cfg);

  /// Resets to rest at shape (psi1, psi2), heading psi3, with angular velocities qd [rad/s].
  void reset(const Vec3& q, const Vec3& qd = Vec3::Zero());
  /// Replaces the physics options (same rig); keeps the state. @throw std::invalid_argument.
  void setConfig(const PhysicsConfig& cfg);

  /// Motor command as DAC counts (signed, clamped to the DAC range) for arm i.
  void setDacCounts(int i, int counts);
  /// Amplifier enable (false: open circuit, no torque, no back-EMF braking).
  void setMotorsEnabled(bool on);
  bool motorsEnabled() const
  {
    return motors_enabled_;
  }
  /// External torque on the free joint [N m] (tests: break-away; disturbance).
  void setExternalTorque(double tau)
  {
    external_torque_ = tau;
  }
  /// Test mode: the arms follow traj exactly (nullptr: back to dynamics).
  void setArmTrajectory(ArmTrajectory traj);

  /// Advances one control cycle (cfg.substeps substeps of cycle/substeps).
  void stepCycle();
  /// Advances one substep of length h [s].
  void step(double h);

  const State& state() const
  {
    return state_;
  }
  /// Joint velocities q' at the current node [rad/s].
  Vec3 velocity() const
  {
    return dyn_.velocity(state_.q, state_.p);
  }
  /// Angular momentum about the pivot [N m s] (pinned) or about the com (free).
  double angularMomentum() const
  {
    return state_.p(0);
  }
  double energy() const
  {
    return dyn_.energy(state_);
  }
  /// Motor voltage after DAC, amplifier and saturation for arm i [V].
  double motorVoltage(int i) const
  {
    return motor_voltage_[i];
  }
  /// Motor torque at the last substep's midpoint for arm i [N m].
  double motorTorque(int i) const
  {
    return motor_torque_[i];
  }
  const StepStats& stats() const
  {
    return stats_;
  }
  const Lagrangian& dynamics() const
  {
    return dyn_;
  }

private:
  // one midpoint step of length h with a subset of unknowns; returns false if Newton failed
  // unknowns are the increments d = q1 - q0; d_fixed holds the prescribed ones
  bool solve(double h, const Vec3& q0, const Vec3& p0, const bool fixed[3], const Vec3& d_fixed, double friction_dir,
             Vec3& d, Vec3& p1, Vec3& reaction, int& iters) const;
  void residual(double h, const Vec3& q0, const Vec3& p0, const Vec3& d, double friction_dir, Vec3& r, Mat3* jac,
                Vec3* p1) const;
  void forces(const Vec3& q0, const Vec3& q1, double h, double friction_dir, Vec3& f, Mat3& df_dv) const;
  void stepMidpoint(double h);

  Lagrangian dyn_;
  State state_;
  bool motors_enabled_ = false;
  int dac_counts_[2] = { 0, 0 };
  double motor_voltage_[2] = { 0.0, 0.0 };
  mutable double motor_torque_[2] = { 0.0, 0.0 };
  double external_torque_ = 0.0;
  ArmTrajectory arm_traj_;
  StepStats stats_;
  double cycle_friction_impulse_ = 0.0;
  Vec3 q_comp_ = Vec3::Zero();  // Kahan compensation of state_.q
};

}  // namespace skater_sim
