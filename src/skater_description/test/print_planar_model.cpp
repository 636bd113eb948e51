// Prints what the C++ planar model (planar_model.h) makes of many URDFs, for the Python test
// test_model_crosslang.py, which compares it with skater_description.model on random rigs.
//   print_planar_model < requests
// Each request line: "URDF_PATH [psi1 psi2]..." (shapes in rad). Output per request: "file PATH",
// then "error MESSAGE" (a ModelError) or one "key value..." line per number (%.17g, exact round
// trip): the bodies, the arm limits, the free joint's dynamics, k_ij pinned and free, and at each
// shape i the mass matrix (row-major), a and b of Prop. 2 per mode; then "end". Exit status 2 on
// a malformed request line.
#include "skater_description/planar_model.h"

#include <Eigen/Core>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sd = skater_description;

namespace
{
void put(const std::string& key, const std::vector<double>& values)
{
  std::printf("%s", key.c_str());
  for (double v : values)
    std::printf(" %.17g", v);
  std::printf("\n");
}

void printRig(const sd::Rig& rig, const std::vector<std::pair<double, double>>& shapes)
{
  const std::pair<const char*, const sd::PlanarBody*> bodies[3] = { { "arm1", &rig.arm1 },
                                                                    { "middle", &rig.middle },
                                                                    { "arm2", &rig.arm2 } };
  for (const auto& b : bodies)
  {
    const std::string n = b.first;
    put(n + ".mass", { b.second->mass });
    put(n + ".com", { b.second->com.x(), b.second->com.y() });
    put(n + ".izz", { b.second->izz });
    put(n + ".pivot", { b.second->pivot.x(), b.second->pivot.y() });
  }
  for (const auto& kv : rig.limits)
    put("limit." + kv.first, { kv.second.lower, kv.second.upper, kv.second.velocity, kv.second.effort });
  put("free_joint", { rig.free_joint.friction, rig.free_joint.damping });
  for (sd::InertiaMode mode : { sd::InertiaMode::kPinned, sd::InertiaMode::kFree })
  {
    const sd::KCoefficients k = sd::inertiaCoefficients(rig, mode);
    const std::string m = sd::toString(mode);
    put(m + ".k", { k.k11, k.k12, k.k13, k.k22, k.k23, k.k33 });
    for (size_t i = 0; i < shapes.size(); ++i)
    {
      const double p1 = shapes[i].first, p2 = shapes[i].second;
      const Eigen::Matrix3d M = k.massMatrix(p1, p2);
      std::vector<double> mv;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          mv.push_back(M(r, c));
      const std::string s = std::to_string(i);
      put(m + ".M." + s, mv);
      const auto a = k.a(p1, p2);
      put(m + ".a." + s, { a[0], a[1], a[2] });
      const auto b = k.b(p1, p2);
      put(m + ".b." + s, { b[0], b[1] });
    }
  }
}
}  // namespace

int main()
{
  std::string line;
  while (std::getline(std::cin, line))
  {
    std::istringstream in(line);
    std::string path;
    if (!(in >> path))
      continue;
    std::vector<std::pair<double, double>> shapes;
    double p1, p2;
    while (in >> p1)
    {
      if (!(in >> p2))
      {
        std::fprintf(stderr, "print_planar_model: request '%s': shapes come in pairs psi1 psi2\n", line.c_str());
        return 2;
      }
      shapes.emplace_back(p1, p2);
    }
    if (!in.eof())
    {
      std::fprintf(stderr, "print_planar_model: request '%s': a shape is not a number\n", line.c_str());
      return 2;
    }
    std::printf("file %s\n", path.c_str());
    try
    {
      printRig(sd::loadRig(path), shapes);
    }
    catch (const sd::ModelError& e)
    {
      std::printf("error %s\n", e.what());
    }
    std::printf("end\n");
    std::fflush(stdout);
  }
  return 0;
}
