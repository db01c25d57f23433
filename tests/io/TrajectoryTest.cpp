// Trajectories (docs/trajectory-format.md) of a hand-made plan: stamps, the control held from each
// step, Sigma + Lambda's position block, the CSV text, the YAML read back by yaml-cpp, and errors.
#include "gbt/io/Trajectory.h"
#include "support/TempDir.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace
{
using gbt::io::TrajectoryOptions;

/// Three states of a 2D double integrator (n = 4), controls held 0, 1 and 1 steps.
gbt::problem::Plan threeStepPlan()
{
    gbt::problem::Plan plan;
    plan.scene = "hand";
    for (unsigned k = 0; k < 3; ++k)
    {
        gbt::problem::PlanState s;
        s.step = k;
        s.mean = Eigen::Vector4d(k, 2.0 * k, 1.0, 2.0);
        s.sigma = Eigen::Matrix4d::Identity() * (1.0 + k);
        s.sigma(0, 1) = s.sigma(1, 0) = 0.25;
        s.lambda = Eigen::Matrix4d::Identity() * 0.5;
        s.collisionBound = 0.25 * k;
        plan.states.push_back(s);
    }
    plan.controls = {{Eigen::Vector2d(9, 9), 0}, {Eigen::Vector2d(1, 2), 1}, {Eigen::Vector2d(3, 4), 1}};
    return plan;
}

TrajectoryOptions options()
{
    TrajectoryOptions o;
    o.dt = 0.5;
    o.workspaceDim = 2;
    o.frameId = "odom";
    return o;
}

TEST(Trajectory, PointsHoldStampsControlsAndPositionCovariance)
{
    const auto points = gbt::io::planTrajectory(threeStepPlan(), options());
    ASSERT_EQ(points.size(), 3u);
    EXPECT_DOUBLE_EQ(points[2].t, 1.0);
    EXPECT_EQ(points[0].control, Eigen::Vector2d(1, 2)); // the control held for 0 steps is skipped
    EXPECT_EQ(points[1].control, Eigen::Vector2d(3, 4));
    EXPECT_EQ(points[2].control.size(), 0);
    Eigen::Matrix2d expected;
    expected << 2.5, 0.25, 0.25, 2.5; // step 1: Sigma = 2 I (+ 0.25 off the diagonal), Lambda = 0.5 I
    EXPECT_EQ(points[1].positionCovariance, expected);
}

TEST(Trajectory, CsvText)
{
    const std::string csv = gbt::io::trajectoryCsv(threeStepPlan(), options());
    std::istringstream in(csv);
    std::string header, row0, row2;
    std::getline(in, header);
    std::getline(in, row0);
    std::getline(in, row2);
    std::getline(in, row2);
    EXPECT_EQ(header, "t,step,x0,x1,x2,x3,u0,u1,cov00,cov01,cov10,cov11,collision_bound");
    EXPECT_EQ(row0, "0,0,0,0,1,2,1,2,1.5,0.25,0.25,1.5,0");
    EXPECT_EQ(row2, "1,2,2,4,1,2,,,3.5,0.25,0.25,3.5,0.5");
}

TEST(Trajectory, YamlIsANavMsgsPath)
{
    const YAML::Node doc = YAML::Load(gbt::io::trajectoryYaml(threeStepPlan(), options()));
    EXPECT_EQ(doc["header"]["frame_id"].as<std::string>(), "odom");
    ASSERT_EQ(doc["poses"].size(), 3u);
    const YAML::Node pose = doc["poses"][1];
    EXPECT_EQ(pose["header"]["frame_id"].as<std::string>(), "odom");
    EXPECT_EQ(pose["header"]["stamp"]["sec"].as<int>(), 0);
    EXPECT_EQ(pose["header"]["stamp"]["nanosec"].as<int>(), 500000000);
    EXPECT_EQ(pose["pose"]["pose"]["position"]["y"].as<double>(), 2.0);
    EXPECT_EQ(pose["pose"]["pose"]["position"]["z"].as<double>(), 0.0);
    EXPECT_EQ(pose["pose"]["pose"]["orientation"]["w"].as<double>(), 1.0);
    const auto cov = pose["pose"]["covariance"].as<std::vector<double>>();
    ASSERT_EQ(cov.size(), 36u);
    EXPECT_EQ(cov[0], 2.5);
    EXPECT_EQ(cov[1], 0.25);
    EXPECT_EQ(cov[6], 0.25);
    EXPECT_EQ(cov[7], 2.5);
    EXPECT_EQ(cov[14], 0.0);  // z: exactly 0 in 2D
    EXPECT_EQ(cov[21], -1.0); // orientation: unknown
    EXPECT_EQ(cov[35], -1.0);
    EXPECT_EQ(pose["control"].as<std::vector<double>>(), (std::vector<double>{3, 4}));
    EXPECT_EQ(doc["poses"][2]["control"].size(), 0u);
    // An exponent form keeps a '.', so YAML 1.1 readers see a float.
    gbt::problem::Plan big = threeStepPlan();
    big.states[2].mean[3] = 1e20;
    const std::string text = gbt::io::trajectoryYaml(big, options());
    EXPECT_NE(text.find("state: [2, 4, 1, 1.0e+20]"), std::string::npos) << text;
    EXPECT_EQ(YAML::Load(text)["poses"][2]["state"][3].as<double>(), 1e20);
}

TEST(Trajectory, WritesByExtensionAndRefusesOthers)
{
    const auto path = gbt::test::tempPath("trajectory.yml");
    gbt::io::writeTrajectory(threeStepPlan(), options(), path.string());
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), gbt::io::trajectoryYaml(threeStepPlan(), options()));
    EXPECT_THROW(gbt::io::requireTrajectoryPath("plan.json"), std::invalid_argument);
    EXPECT_NO_THROW(gbt::io::requireTrajectoryPath("plan.CSV"));
}

TEST(Trajectory, RefusesBadSettingsAndPlans)
{
    TrajectoryOptions o = options();
    o.dt = 0.0;
    EXPECT_THROW(gbt::io::planTrajectory(threeStepPlan(), o), std::invalid_argument);
    o = options();
    o.workspaceDim = 5;
    EXPECT_THROW(gbt::io::planTrajectory(threeStepPlan(), o), std::invalid_argument);
    gbt::problem::Plan plan = threeStepPlan();
    plan.controls.pop_back(); // the steps no longer add up to the states
    EXPECT_THROW(gbt::io::planTrajectory(plan, options()), std::invalid_argument);
}
} // namespace
