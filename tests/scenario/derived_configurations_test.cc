// Derived configurations (docs/scenario.md, "Derived configurations"): a scenario without park, carry
// and spot loads with values that pass Assumption 1's checks, the same values every time; given values
// are kept; and what cannot be derived or does not reach is refused naming the frames involved.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "geometry/region_queries.h"
#include "scenario/derived_configurations.h"
#include "scenario/scenario.h"
#include "scenario/self_contact.h"
#include "support/scratch_folder.h"

namespace ferry::scenario {
namespace {
namespace fs = std::filesystem;

const fs::path kAssets = fs::path(FERRY_ASSETS_DIR);

double worst_margin(const Agent& agent, const Eigen::VectorXd& offset, const std::vector<Region>& regions) {
  Agent shifted = agent;
  shifted.park_offset = offset;
  double margin = 1e300;
  for (const Region& r : regions)
    margin = std::min(margin, geometry::containment_margin(agent.chain->posed_ellipsoids(agent.chain->link_poses(shifted.parking_configuration(r))), r.ball));
  return margin;
}

TEST(DerivedConfigurations, ScenarioWithoutParkCarrySpotLoads) {
  const Scenario s = load_scenario(kAssets / "scenarios" / "derived_configurations.yaml");
  ASSERT_EQ(s.agents.size(), 2u);
  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_TRUE(o.spot_derived);
  EXPECT_NEAR(o.spot.z(), 0.05, 1e-12);  // the 0.1 m cube rests on the floor
  for (const Agent& a : s.agents) {
    EXPECT_TRUE(a.park_derived);
    EXPECT_TRUE(a.carry_derived);
    // Containment is what the park search maximizes, with the arm joint a quarter of its range from
    // its limits [-1.3, 1.9]: better than the bundled scenarios' hand-made base offset at that angle.
    EXPECT_GE(worst_margin(a, a.park_offset, s.regions), s.simulation.epsilon);
    EXPECT_GE(a.park_offset[2], -1.3 + 0.8 - 1e-9);
    EXPECT_LE(a.park_offset[2], 1.9 - 0.8 + 1e-9);
    const Eigen::Vector3d hand_made_base(-0.17, 0.0, a.park_offset[2]);
    EXPECT_GE(worst_margin(a, a.park_offset, s.regions), worst_margin(a, hand_made_base, s.regions) - 1e-9);
    for (const Region& r : s.regions) {
      const GraspReach reach = grasp_reach(a, a.carry_offset, o, r);
      EXPECT_LE(reach.to_volume, kGraspReach);
      // The search aims at the object's frame origin; the arm's joint bounds may stop it a little short.
      EXPECT_LT(reach.to_origin, 0.01);
      EXPECT_EQ(self_contact(*a.chain, a.parking_configuration(r)), "");
      EXPECT_EQ(self_contact(*a.chain, a.carrying_configuration(r),
                             o.chain->posed_ellipsoids(o.chain->link_poses(Eigen::VectorXd(0), o.rest_pose(r))), o.name),
                "");
    }
  }
}

TEST(DerivedConfigurations, DerivationIsDeterministic) {
  const Scenario a = load_scenario(kAssets / "scenarios" / "derived_configurations.yaml");
  const Scenario b = load_scenario(kAssets / "scenarios" / "derived_configurations.yaml");
  EXPECT_EQ(a.agents[0].park_offset, b.agents[0].park_offset);
  EXPECT_EQ(a.agents[1].carry_offset, b.agents[1].carry_offset);
  EXPECT_EQ(a.objects[0].spot, b.objects[0].spot);
}

TEST(DerivedConfigurations, GivenValuesAreKept) {
  const Scenario s = load_scenario(kAssets / "scenarios" / "paper_sec5_ltl.yaml");
  EXPECT_FALSE(s.agents[0].park_derived);
  EXPECT_FALSE(s.agents[0].carry_derived);
  EXPECT_FALSE(s.objects[0].spot_derived);
  EXPECT_EQ(s.agents[0].carry_offset, Eigen::Vector3d(-0.17, 0.0, -0.9038499822912326));
  EXPECT_EQ(s.objects[0].spot, geometry::Vec3(0.3465063509461096, 0.0, 0.05));
}

// Replaces the first occurrence of `from`, which must exist.
void replace(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

class DerivationRejection : public ::testing::Test {
 protected:
  test::ScratchFolder scratch_;

  // The bundled LTL scenario with model paths made absolute and `from` replaced by `to`.
  std::string edited(const std::string& from, const std::string& to) const {
    std::ifstream in(kAssets / "scenarios" / "paper_sec5_ltl.yaml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    for (std::size_t at; (at = text.find("../models/")) != std::string::npos;) text.replace(at, 10, (kAssets / "models").string() + "/");
    replace(text, from, to);
    return text;
  }
  std::string error_of(const std::string& text) const {
    const fs::path path = scratch_.path() / "scenario.yaml";
    std::ofstream(path) << text;
    try {
      load_scenario(path);
    } catch (const InputError& error) {
      return error.what();
    }
    ADD_FAILURE() << "accepted";
    return "";
  }
};

TEST_F(DerivationRejection, GivenCarryOutOfReachNamesTheFrames) {
  const std::string message = error_of(edited("carry: [-0.17, 0.0, -0.9038499822912326]", "carry: [-0.17, 0.0, 0.5]"));
  for (const char* fragment : {"agents[0].carry", "frame origin of the end-effector link 'ee'", "collision volume of object o1",
                               "object frame at [-1.6534936490538903, -3, 0.050000000000000003] in region pi1", "at most 0.02"})
    EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
  EXPECT_EQ(message.find("last leaf link"), std::string::npos) << "the bundled agent names its end-effector";
}

TEST_F(DerivationRejection, UnreachableSpotWithoutCarry) {
  std::string text = edited("    carry: [-0.17, 0.0, -0.9038499822912326]\n", "");
  replace(text, "spot: [0.3465063509461096, 0.0, 0.05]", "spot: [0.0, 0.0, 0.9]");
  const std::string message = error_of(text);
  for (const char* fragment : {"agents[0].carry", "not given, and no carrying configuration was found", "end-effector link 'ee'",
                               "object's frame origin at its spot", "give it explicitly"})
    EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
}

TEST_F(DerivationRejection, HeldObjectTouchingTheBase) {
  std::string text = edited("park: [-0.17, 0.0, 1.5707963267948966]\n    carry: [-0.17, 0.0, -0.9038499822912326]",
                            "park: [-0.45, 0.0, 1.5707963267948966]\n    carry: [-0.1, 0.0, -1.3]");
  replace(text, "spot: [0.3465063509461096, 0.0, 0.05]", "spot: [0.2, 0.0, 0.05]");
  const std::string message = error_of(text);
  for (const char* fragment : {"agents[0].carry", "holding o1, object o1 touches link 'base'", "self-contact"})
    EXPECT_NE(message.find(fragment), std::string::npos) << fragment << " in: " << message;
}

TEST_F(DerivationRejection, DefaultEndEffectorIsNamed) {
  // The bundled agent without its <ferry_end_effector> line: the last leaf link, 'ee', is taken.
  const fs::path models = scratch_.path() / "models";
  fs::create_directories(models / "meshes");
  for (const auto& entry : fs::directory_iterator(kAssets / "models" / "meshes")) fs::copy_file(entry.path(), models / "meshes" / entry.path().filename());
  std::ifstream in(kAssets / "models" / "paper_agent.urdf");
  std::stringstream urdf;
  urdf << in.rdbuf();
  std::string text = urdf.str();
  const std::string tag = "<ferry_end_effector link=\"ee\"/>";
  text.erase(text.find(tag), tag.size());
  std::ofstream(models / "agent.urdf") << text;
  std::string scenario = edited("carry: [-0.17, 0.0, -0.9038499822912326]", "carry: [-0.17, 0.0, 0.5]");
  replace(scenario, (kAssets / "models" / "paper_agent.urdf").string(), (models / "agent.urdf").string());
  const std::string message = error_of(scenario);
  EXPECT_NE(message.find("end-effector link 'ee' (the URDF's last leaf link, taken because it has no <ferry_end_effector"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace ferry::scenario
