// Parameter loading and validation of the sim node (node_config.h).
#include "skater_sim/node_config.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace skater_sim
{
namespace
{
std::string str(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& key, const std::string& what)
{
  throw std::invalid_argument("parameter '~" + key + "': " + what);
}

// typed access through the workspace's one reader; its messages name '~key'
const skater_params::ParamMap kNoParams;
const skater_params::ParamReader kReader{ kNoParams, "~" };
double asDouble(const std::string& key, const ParamValue& v)
{
  return kReader.asDouble(key, v);
}
std::string asString(const std::string& key, const ParamValue& v)
{
  return kReader.asString(key, v);
}
bool asBool(const std::string& key, const ParamValue& v)
{
  return kReader.asBool(key, v);
}
long asInt(const std::string& key, const ParamValue& v)
{
  return kReader.asInt(key, v);
}

/// One physics option: read and write it as a double; integral for int and bool fields.
struct Option
{
  std::function<double(const PhysicsConfig&)> get;
  std::function<void(PhysicsConfig&, double)> set;
  bool integral;
};

/// field: a generic lambda returning a reference to the option's member of a (const) config.
template <typename Field>
Option option(Field field)
{
  using T = std::decay_t<decltype(field(std::declval<PhysicsConfig&>()))>;
  return { [field](const PhysicsConfig& c) { return double(field(c)); },
           [field](PhysicsConfig& c, double v) { field(c) = static_cast<T>(v); },  // bool: v != 0
           !std::is_floating_point<T>::value };
}

#define SKATER_OPTION(member) option([](auto& c) -> auto& { return c.member; })

const std::map<std::string, Option>& physicsOptions()
{
  static const std::map<std::string, Option> m = {
    { "free_joint/coulomb_torque", SKATER_OPTION(free_joint.coulomb_torque) },
    { "free_joint/static_torque", SKATER_OPTION(free_joint.static_torque) },
    { "free_joint/stick_velocity", SKATER_OPTION(free_joint.stick_velocity) },
    { "free_joint/damping", SKATER_OPTION(free_joint.damping) },
    { "free_joint/tether_stiffness", SKATER_OPTION(free_joint.tether_stiffness) },
    { "free_joint/tether_neutral", SKATER_OPTION(free_joint.tether_neutral) },
    { "free_joint/tilt_angle", SKATER_OPTION(free_joint.tilt_angle) },
    { "free_joint/tilt_direction", SKATER_OPTION(free_joint.tilt_direction) },
    { "stops/enabled", SKATER_OPTION(stops.enabled) },
    { "stops/stiffness", SKATER_OPTION(stops.stiffness) },
    { "stops/damping", SKATER_OPTION(stops.damping) },
    { "motor/torque_constant", SKATER_OPTION(motor.torque_constant) },
    { "motor/back_emf", SKATER_OPTION(motor.back_emf) },
    { "motor/resistance", SKATER_OPTION(motor.resistance) },
    { "motor/rotor_inertia", SKATER_OPTION(motor.rotor_inertia) },
    { "motor/amp_gain", SKATER_OPTION(motor.amp_gain) },
    { "motor/supply_voltage", SKATER_OPTION(motor.supply_voltage) },
    { "substeps", SKATER_OPTION(substeps) },
    { "order", SKATER_OPTION(order) },
    { "gravity", SKATER_OPTION(gravity) },
  };
  return m;
}

#undef SKATER_OPTION

bool integral(const std::string& key)
{
  const auto it = physicsOptions().find(key);
  return it != physicsOptions().end() && it->second.integral;
}

}  // namespace

std::vector<std::string> physicsOptionNames()
{
  std::vector<std::string> v;
  for (const auto& kv : physicsOptions())
    v.push_back(kv.first);
  return v;
}

std::map<std::string, double> physicsOptionValues(const PhysicsConfig& cfg)
{
  std::map<std::string, double> v;
  for (const auto& kv : physicsOptions())
    v[kv.first] = kv.second.get(cfg);
  return v;
}

void setPhysicsOption(PhysicsConfig& cfg, const std::string& key, double value)
{
  const auto it = physicsOptions().find(key);
  if (it == physicsOptions().end())
  {
    std::string names;
    for (const auto& n : physicsOptionNames())
      names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("physics option '" + key + "' unknown; known: " + names);
  }
  if (!std::isfinite(value) || (integral(key) && value != std::floor(value)))
    throw std::invalid_argument("physics option '" + key + "' = " + str(value) + " is not a valid " +
                                (integral(key) ? "integer" : "number"));
  it->second.set(cfg, value);
}

void validateInitialState(const Vec3& q, const Vec3& qd, const skater_description::Rig& rig)
{
  if (!q.allFinite() || !qd.allFinite())
    throw std::invalid_argument("initial state is not finite");
  for (int i = 0; i < 2; ++i)
  {
    const auto& lim = rig.limits.at(rig.joint_names[i]);
    if (!(q(i + 1) >= lim.lower && q(i + 1) <= lim.upper))
      throw std::invalid_argument(std::string(i == 0 ? "psi1" : "psi2") + " = " + str(q(i + 1)) +
                                  " rad is outside the joint limits [" + str(lim.lower) + ", " + str(lim.upper) +
                                  "] of " + rig.joint_names[i]);
  }
}

namespace
{
const ParamValue* lookup(const ParamMap& params, const std::string& k)
{
  const auto it = params.find(k);
  return it == params.end() ? nullptr : &it->second;
}

/// The node's own top-level keys (mode, clock, transport, ..., initial/*); the physics and the
/// box start from the mode's defaults.
void readTopLevel(const ParamMap& params, const skater_description::Rig& rig, NodeConfig& c)
{
  const auto get = [&](const std::string& k) { return lookup(params, k); };
  if (auto v = get("mode"))
    c.mode = asString("mode", *v);
  if (c.mode != "memo-ideal" && c.mode != "rig")
    fail("mode", "'" + c.mode + "' unknown; allowed 'memo-ideal' or 'rig'");
  if (auto v = get("clock"))
    c.clock = asString("clock", *v);
  if (c.clock != "lockstep" && c.clock != "realtime")
    fail("clock", "'" + c.clock + "' unknown; allowed 'lockstep' or 'realtime'");
  if (auto v = get("transport"))
    c.transport = asString("transport", *v);
  if (auto v = get("inertia"))
    c.inertia = asString("inertia", *v);
  if (c.inertia != "pinned" && c.inertia != "free")
    fail("inertia", "'" + c.inertia + "' unknown; allowed 'pinned' or 'free'");
  if (auto v = get("seed"))
  {
    const long s = asInt("seed", *v);
    if (s < 0)
      fail("seed", str(double(s)) + " must be >= 0");
    c.seed = uint64_t(s);
  }
  if (auto v = get("ground_truth_rate"))
    c.ground_truth_rate = asDouble("ground_truth_rate", *v);
  if (!(c.ground_truth_rate > 0 && c.ground_truth_rate <= 2500))
    fail("ground_truth_rate", str(c.ground_truth_rate) + " Hz out of range; allowed (0, 2500] Hz");
  if (auto v = get("publish_tf"))
    c.publish_tf = asBool("publish_tf", *v);
  if (auto v = get("realtime_priority"))
    c.realtime_priority = asBool("realtime_priority", *v);

  c.physics = configForMode(c.mode, rig);
  c.physics.inertia = skater_description::parseInertiaMode(c.inertia);
  c.box = BoxConfig::defaults();
  c.box.lockstep = c.clock == "lockstep";
  c.box.seed = c.seed;
  if (auto v = get("watchdog_ms"))
  {
    const double ms = asDouble("watchdog_ms", *v);
    const double u = std::round(ms * 10.0);
    if (!(u >= skater_can::kWatchdogMin100us && u <= skater_can::kWatchdogMax100us && std::abs(ms * 10 - u) < 1e-9))
      fail("watchdog_ms", str(ms) + " ms out of range; allowed 0.4 .. 25 ms in steps of 0.1 ms");
    c.box.watchdog_100us = uint8_t(u);
  }
  const double mid1 = 0.5 * (rig.limits.at(rig.joint_names[0]).lower + rig.limits.at(rig.joint_names[0]).upper);
  const double mid2 = 0.5 * (rig.limits.at(rig.joint_names[1]).lower + rig.limits.at(rig.joint_names[1]).upper);
  c.initial_q = Vec3(0.0, mid1, mid2);
  const char* init_keys[3] = { "initial/psi3", "initial/psi1", "initial/psi2" };
  for (int i = 0; i < 3; ++i)
    if (auto v = get(init_keys[i]))
      c.initial_q(i) = asDouble(init_keys[i], *v);
}

bool isTopLevelKey(const std::string& k)
{
  static const std::vector<std::string> top = { "mode",         "clock",
                                                "transport",    "inertia",
                                                "seed",         "ground_truth_rate",
                                                "publish_tf",   "realtime_priority",
                                                "watchdog_ms",  "initial/psi3",
                                                "initial/psi1", "initial/psi2",
                                                "urdf" };
  return std::find(top.begin(), top.end(), k) != top.end();
}

/// ~physics/NAME (sub = NAME) onto c.physics.
void applyPhysicsOption(const std::string& k, const std::string& sub, const ParamValue& v, NodeConfig& c)
{
  if (!physicsOptions().count(sub))
  {
    std::string n;
    for (const auto& s : physicsOptionNames())
      n += (n.empty() ? "" : ", ") + s;
    fail(k, "unknown physics option; known: physics/{" + n + "}");
  }
  const double d = integral(sub) && v.type == ParamValue::Type::kBool ? (v.b ? 1 : 0) : asDouble(k, v);
  try
  {
    setPhysicsOption(c.physics, sub, d);
  }
  catch (const std::invalid_argument& e)
  {
    fail(k, e.what());
  }
}

/// ~sensors/NAME (sub = NAME) onto c.box's pots and encoder.
void applySensorOption(const std::string& k, const std::string& sub, const ParamValue& v, NodeConfig& c)
{
  const double d = asDouble(k, v);
  for (int i = 0; i < 2; ++i)
  {
    const std::string p = "pot" + std::to_string(i + 1) + "/";
    if (sub.rfind(p, 0) != 0)
      continue;
    const std::string f = sub.substr(p.size());
    auto& pp = c.box.pots[i];
    double* field = f == "gain_error"   ? &pp.gain_error :
                    f == "offset_error" ? &pp.offset_error :
                    f == "noise_counts" ? &pp.noise_counts :
                    f == "zero_angle"   ? &pp.zero_angle :
                    f == "range"        ? &pp.range :
                                          nullptr;
    if (field)
    {
      *field = d;
      return;
    }
  }
  if (sub == "encoder/counts_per_rev")
  {
    c.box.encoder.counts_per_rev = int(asInt(k, v));
    return;
  }
  fail(k, "unknown sensor option; known: sensors/pot{1,2}/{gain_error, offset_error, noise_counts, "
          "zero_angle, range}, sensors/encoder/counts_per_rev");
}

/// The cores' own checks, their keys prefixed with the node's.
void validate(NodeConfig& c, const skater_description::Rig& rig)
{
  const auto rekey = [](const std::invalid_argument& e, const std::string& prefix) {
    std::string m = e.what();
    const std::string tag = "parameter '";
    if (m.rfind(tag, 0) == 0)
      m.insert(tag.size(), prefix);
    return std::invalid_argument(m);
  };
  try
  {
    c.physics.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw rekey(e, "~physics/");
  }
  try
  {
    c.box.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw rekey(e, "~");
  }
  try
  {
    validateInitialState(c.initial_q, Vec3::Zero(), rig);
  }
  catch (const std::invalid_argument& e)
  {
    fail("initial", e.what());
  }
}
}  // namespace

NodeConfig loadNodeConfig(const ParamMap& params, const skater_description::Rig& rig)
{
  NodeConfig c;
  readTopLevel(params, rig, c);
  for (const auto& kv : params)
  {
    const std::string& k = kv.first;
    if (k.rfind("effective_physics/", 0) == 0)
      continue;  // written by the node itself (the physics in use), not an input
    if (k.rfind("physics/", 0) == 0)
      applyPhysicsOption(k, k.substr(8), kv.second, c);
    else if (k.rfind("sensors/", 0) == 0)
      applySensorOption(k, k.substr(8), kv.second, c);
    else if (!isTopLevelKey(k))
      fail(k, "unknown parameter of the sim node");
  }
  validate(c, rig);
  return c;
}

}  // namespace skater_sim
