// The C++ planar model (planar_model.h) against the Python library skater_description.model on
// the rig's URDF and on broken variants of it: the test runs /usr/bin/python3 test/print_model.py
// and compares every body number and k_ij, and every validation message, with the C++ result.
// No number is copied here: both sides read the same URDF text.
#include <gtest/gtest.h>

#include "skater_description/planar_model.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace sd = skater_description;

namespace
{
std::string readFile(const std::string& p)
{
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs the Python model on a URDF file: map key -> text value ("error" -> message).
std::map<std::string, std::string> python(const std::string& urdf_path)
{
  const std::string cmd = "PYTHONPATH=" SKATER_DESCRIPTION_PYSRC ":" SKATER_PYDEPS ":${PYTHONPATH:-} "
                          "/usr/bin/python3 " SKATER_PRINT_MODEL " '" +
                          urdf_path + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p)
    throw std::runtime_error("cannot run " + cmd);
  std::map<std::string, std::string> out;
  char line[4096];
  std::string all;
  while (std::fgets(line, sizeof(line), p))
  {
    std::string s(line);
    all += s;
    if (!s.empty() && s.back() == '\n')
      s.pop_back();
    const auto sp = s.find(' ');
    if (sp != std::string::npos)
      out[s.substr(0, sp)] = s.substr(sp + 1);
  }
  const int rc = pclose(p);
  if (rc != 0 || out.empty())
    throw std::runtime_error("python model failed (rc " + std::to_string(rc) + "): " + all);
  return out;
}

std::string writeTemp(const std::string& text, const std::string& tag)
{
  const std::string path = std::string(::testing::TempDir()) + "skater_planar_" + tag + ".urdf";
  std::ofstream(path) << text;
  return path;
}

double num(const std::map<std::string, std::string>& m, const std::string& k)
{
  auto it = m.find(k);
  if (it == m.end())
    throw std::runtime_error("python output lacks " + k);
  return std::stod(it->second);
}

std::string replaceOnce(std::string s, const std::string& from, const std::string& to)
{
  const auto pos = s.find(from);
  if (pos == std::string::npos)
    throw std::runtime_error("URDF text lacks '" + from + "'");
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST(PlanarModel, BodiesAndKMatchPython)
{
  const auto py = python(SKATER_URDF);
  ASSERT_EQ(py.count("error"), 0u) << py.at("error");
  const sd::Rig rig = sd::loadRig(SKATER_URDF);
  const std::pair<const char*, const sd::PlanarBody*> bodies[3] = { { "arm1", &rig.arm1 },
                                                                    { "middle", &rig.middle },
                                                                    { "arm2", &rig.arm2 } };
  for (const auto& b : bodies)
  {
    const std::string n = b.first;
    EXPECT_NEAR(b.second->mass, num(py, n + ".mass"), 1e-15) << n;
    EXPECT_NEAR(b.second->com.x(), num(py, n + ".com_x"), 1e-15) << n;
    EXPECT_NEAR(b.second->com.y(), num(py, n + ".com_y"), 1e-15) << n;
    EXPECT_NEAR(b.second->izz, num(py, n + ".izz"), 1e-17) << n;
    EXPECT_NEAR(b.second->pivot.x(), num(py, n + ".pivot_x"), 1e-15) << n;
    EXPECT_NEAR(b.second->pivot.y(), num(py, n + ".pivot_y"), 1e-15) << n;
  }
  EXPECT_DOUBLE_EQ(rig.free_joint.friction, num(py, "free_joint.friction"));
  EXPECT_DOUBLE_EQ(rig.free_joint.damping, num(py, "free_joint.damping"));
  for (const char* mode : { "pinned", "free" })
  {
    const sd::KCoefficients k = sd::inertiaCoefficients(rig, sd::parseInertiaMode(mode));
    const std::string m = mode;
    const std::pair<const char*, double> ks[6] = { { "k11", k.k11 }, { "k12", k.k12 }, { "k13", k.k13 },
                                                   { "k22", k.k22 }, { "k23", k.k23 }, { "k33", k.k33 } };
    for (const auto& kv : ks)
      EXPECT_NEAR(kv.second, num(py, m + "." + kv.first), 1e-16) << m << "." << kv.first;
  }
}

TEST(PlanarModel, FreeJointHeightIsTheUrdfOrigin)
{
  // the simulator's middle_body tf reads it from the Rig (it parsed the URDF a second time before)
  const std::string text = readFile(SKATER_URDF);
  EXPECT_DOUBLE_EQ(sd::loadRig(text).free_joint_z, 0.10);
  const std::string moved = replaceOnce(text, "<origin xyz=\"0 0 0.10\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>",
                                        "<origin xyz=\"0 0 0.37\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 0 1\"/>");
  EXPECT_DOUBLE_EQ(sd::loadRig(moved).free_joint_z, 0.37);
}

TEST(PlanarModel, PropTwoFunctionsAreConsistent)
{
  const sd::KCoefficients k = sd::inertiaCoefficients(sd::loadRig(SKATER_URDF), sd::InertiaMode::kFree);
  for (double p1 : { 0.9, 2.0, 4.5 })
    for (double p2 : { 1.1, 3.0, 5.2 })
    {
      const Eigen::Matrix3d M = k.massMatrix(p1, p2);
      // a_i are the column sums of M (total momentum per unit theta_i'), Prop. 2
      const auto a = k.a(p1, p2);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(M.col(i).sum(), a[i], 1e-15);
      const auto b = k.b(p1, p2);
      EXPECT_NEAR(b[0], -a[0] / (a[0] + a[1] + a[2]), 1e-15);
      EXPECT_NEAR(b[1], -a[2] / (a[0] + a[1] + a[2]), 1e-15);
    }
  EXPECT_THROW(sd::parseInertiaMode("floating"), sd::ModelError);
}

TEST(PlanarModel, ValidationMessagesMatchPython)
{
  const std::string good = readFile(SKATER_URDF);
  ASSERT_FALSE(good.empty());
  const std::vector<std::pair<std::string, std::string>> cases = {
    { "mass", replaceOnce(good, "<mass value=\"0.253\"/>", "<mass value=\"-0.253\"/>") },
    { "inertia_pd", replaceOnce(good, "izz=\"8.970000000e-04\"", "izz=\"-8.970000000e-04\"") },
    { "triangle", replaceOnce(good, "izz=\"8.970000000e-04\"", "izz=\"8.970000000e-02\"") },
    { "limit", replaceOnce(good, "<limit lower=\"0.848\"", "<limit lower=\"-0.848\"") },
    { "axis", replaceOnce(good, "<axis xyz=\"0 0 1\"/>\n    <dynamics damping=\"2.0e-5\"",
                          "<axis xyz=\"0 1 0\"/>\n    <dynamics damping=\"2.0e-5\"") },
    { "friction", replaceOnce(good, "friction=\"4.0e-4\"", "friction=\"-4.0e-4\"") },
    { "offaxis", replaceOnce(good, "<origin xyz=\"0.162 0 0.024\"", "<origin xyz=\"0.162 0.01 0.024\"") },
    { "missing", replaceOnce(good, "name=\"arm2_joint\"", "name=\"arm2_hinge\"") },
    { "type", replaceOnce(good, "name=\"free_joint\" type=\"continuous\"", "name=\"free_joint\" type=\"fixed\"") },
  };
  for (const auto& c : cases)
  {
    const std::string path = writeTemp(c.second, c.first);
    const auto py = python(path);
    ASSERT_EQ(py.count("error"), 1u) << c.first << ": Python accepted the broken URDF";
    try
    {
      sd::loadRig(path);
      ADD_FAILURE() << c.first << ": C++ accepted the broken URDF";
    }
    catch (const sd::ModelError& e)
    {
      EXPECT_EQ(std::string(e.what()), py.at("error")) << c.first;
    }
    // the XML text itself is accepted as input too
    EXPECT_THROW(sd::loadRig(c.second), sd::ModelError) << c.first;
    std::remove(path.c_str());
  }
  EXPECT_THROW(sd::loadRig("<robot name='x'><link name='a'/>"), sd::ModelError);
  EXPECT_THROW(sd::loadRig("/nonexistent/skater.urdf"), sd::ModelError);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
