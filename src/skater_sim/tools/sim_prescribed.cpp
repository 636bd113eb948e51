// The simulator's free joint under prescribed arm motions (skater_sim::Physics in its test mode:
// the arms follow the given path exactly), for cross-checks of other models of the rig, e.g.
// skater_planner's friction-aware BodyModel (tests/test/test_friction_model.py).
//   sim_prescribed URDF MODE HOLD [key=value ...] < samples
// MODE: rig | memo-ideal (configForMode); key=value: any ~physics option of the sim node, e.g.
// free_joint/tilt_angle=0. samples: lines "t psi1 psi2 psi1' psi2'" [s, rad, rad/s], t increasing;
// between samples the arms follow the cubic Hermite interpolant. The body starts at rest,
// psi3 = 0. Output: first the physics in use as "# key value" lines (setPhysicsOption names, and
// "# inertia pinned|free"), then "t psi3 p stuck" at every sample time, then every sample spacing
// for HOLD s with the arms held at the last sample. Exit status 2 with a message on bad input.
#include "skater_sim/node_config.h"
#include "skater_sim/physics.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
struct Sample
{
  double t, p[2], v[2];
};

void hermite(const Sample& a, const Sample& b, double t, double& p1, double& p2)
{
  const double h = b.t - a.t, s = (t - a.t) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
               h11 = s * s * (s - 1);
  double out[2];
  for (int i = 0; i < 2; ++i)
    out[i] = h00 * a.p[i] + h10 * h * a.v[i] + h01 * b.p[i] + h11 * h * b.v[i];
  p1 = out[0];
  p2 = out[1];
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: sim_prescribed URDF MODE HOLD [key=value ...] < samples\n");
    return 2;
  }
  try
  {
    const auto rig = skater_description::loadRig(argv[1]);
    auto cfg = skater_sim::configForMode(argv[2], rig);
    const double hold = std::stod(argv[3]);
    if (!(hold >= 0 && hold <= 600))
      throw std::invalid_argument("HOLD = " + std::string(argv[3]) + " s must be in [0, 600]");
    for (int i = 4; i < argc; ++i)
    {
      const std::string kv = argv[i];
      const auto eq = kv.find('=');
      if (eq == std::string::npos)
        throw std::invalid_argument("option '" + kv + "' is not key=value");
      skater_sim::setPhysicsOption(cfg, kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
    }
    std::vector<Sample> s;
    Sample x;
    while (std::cin >> x.t >> x.p[0] >> x.p[1] >> x.v[0] >> x.v[1])
    {
      if (!s.empty() && !(x.t > s.back().t))
        throw std::invalid_argument("sample times must increase (t = " + std::to_string(x.t) + ")");
      s.push_back(x);
    }
    if (!std::cin.eof())
      throw std::invalid_argument("sample line " + std::to_string(s.size() + 1) +
                                  " is not 't psi1 psi2 psi1_dot psi2_dot' (5 numbers)");
    if (s.size() < 2)
      throw std::invalid_argument("need at least 2 samples");
    for (const auto& kv : skater_sim::physicsOptionValues(cfg))
      std::printf("# %s %.17g\n", kv.first.c_str(), kv.second);
    std::printf("# inertia %s\n", cfg.inertia == skater_description::InertiaMode::kFree ? "free" : "pinned");
    skater_sim::Physics sim(rig, cfg);
    sim.reset(skater_sim::Vec3(0.0, s[0].p[0], s[0].p[1]));
    const double t0 = s[0].t;
    std::size_t seg = 0;
    sim.setArmTrajectory([&](double t, double& p1, double& p2) {
      t += t0;
      if (t >= s.back().t)
      {
        p1 = s.back().p[0];
        p2 = s.back().p[1];
        return;
      }
      while (seg + 1 < s.size() && s[seg + 1].t < t)
        ++seg;
      while (seg > 0 && s[seg].t > t)
        --seg;
      hermite(s[seg], s[seg + 1], t, p1, p2);
    });
    const double h = cfg.cycle / cfg.substeps;
    auto emit = [&](double t) {
      const auto& st = sim.state();
      std::printf("%.9f %.12f %.12e %d\n", t, st.q(0), st.p(0), st.stuck ? 1 : 0);
    };
    emit(s[0].t);
    const double spacing = s[1].t - s[0].t;
    const double t_end = s.back().t + hold;
    double next = s[0].t;
    std::size_t k = 1;
    while (true)
    {
      next = k < s.size() ? s[k].t : s.back().t + (k - s.size() + 1) * spacing;
      if (next > t_end + 1e-12)
        break;
      while (sim.state().time + t0 < next - 0.5 * h)
        sim.step(h);
      emit(next);
      ++k;
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "sim_prescribed: %s\n", e.what());
    return 2;
  }
  return 0;
}
