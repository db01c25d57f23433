#include "gbt/io/PlanFile.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

namespace
{
using gbt::problem::Plan;
using gbt::problem::PlanControl;
using gbt::problem::PlanState;

/// A plan with 3 states (n = 2), two controls (1 + 1 steps) and numbers that do not print
/// exactly in a short decimal form.
Plan makePlan()
{
    Plan plan;
    plan.scene = "narrow \"passage\" \xc3\xa4";
    plan.planner = "sst";
    plan.metric = "wasserstein";
    plan.seed = 4294967295u;
    plan.solved = true;
    plan.exact = false;
    plan.pSafe = 0.95;
    plan.checker = "sum_of_bounds";
    plan.timeToFirstSolution = 0.1 + 0.2;
    plan.planningTime = 10.0;
    plan.cost = 128.6 / 3.0;
    plan.iterations = 123456789012ULL;
    plan.treeSize = 2345;
    for (unsigned k = 0; k < 3; ++k)
    {
        PlanState s;
        s.step = k;
        s.mean = Eigen::Vector2d(10.0 + k / 3.0, k == 0 ? -0.0 : 4.9e-324 * k);
        Eigen::Matrix2d sigma;
        sigma << 1.0 + k * 3.141592653589793, 0.1 / 7.0, 0.1 / 7.0, 2.0 / 3.0;
        s.sigma = sigma;
        Eigen::Matrix2d lambda;
        lambda << 1e-17 * k, -3.5e-5, 2.2250738585072014e-308, std::nextafter(1.0, 2.0);
        s.lambda = lambda;
        s.collisionBound = 1e-9 * (k + 1) / 3.0;
        plan.states.push_back(s);
    }
    PlanControl c0;
    c0.u = Eigen::Vector2d(9.999999999999998, -1.0 / 3.0);
    c0.steps = 1;
    PlanControl c1;
    c1.u = Eigen::Vector2d(0.0, 5.0);
    c1.steps = 1;
    plan.controls = {c0, c1};
    plan.goalMissBound = 0.01 / 3.0;
    plan.maxCollisionBound = 0.02 / 7.0;
    plan.pathCollisionBound = 0.03 / 7.0;
    plan.pathRisk = true;
    plan.costHistory = {{0.04, 150.0 / 7.0}, {1.5, 128.6 / 3.0}};
    return plan;
}

/// Exact (bitwise for doubles) comparison of every field written to the plan file.
void expectSamePlan(const Plan &a, const Plan &b)
{
    EXPECT_EQ(a.scene, b.scene);
    EXPECT_EQ(a.planner, b.planner);
    EXPECT_EQ(a.metric, b.metric);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.solved, b.solved);
    EXPECT_EQ(a.exact, b.exact);
    EXPECT_EQ(a.pSafe, b.pSafe);
    EXPECT_EQ(a.checker, b.checker);
    EXPECT_EQ(a.timeToFirstSolution, b.timeToFirstSolution);
    EXPECT_EQ(a.planningTime, b.planningTime);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.treeSize, b.treeSize);
    ASSERT_EQ(a.states.size(), b.states.size());
    for (std::size_t i = 0; i < a.states.size(); ++i)
    {
        SCOPED_TRACE("state " + std::to_string(i));
        EXPECT_EQ(a.states[i].step, b.states[i].step);
        ASSERT_EQ(a.states[i].mean.size(), b.states[i].mean.size());
        EXPECT_TRUE(a.states[i].mean == b.states[i].mean);
        for (Eigen::Index k = 0; k < a.states[i].mean.size(); ++k)
        {
            EXPECT_EQ(std::signbit(a.states[i].mean[k]), std::signbit(b.states[i].mean[k]));
        }
        ASSERT_EQ(a.states[i].sigma.rows(), b.states[i].sigma.rows());
        ASSERT_EQ(a.states[i].sigma.cols(), b.states[i].sigma.cols());
        EXPECT_TRUE(a.states[i].sigma == b.states[i].sigma);
        ASSERT_EQ(a.states[i].lambda.rows(), b.states[i].lambda.rows());
        ASSERT_EQ(a.states[i].lambda.cols(), b.states[i].lambda.cols());
        EXPECT_TRUE(a.states[i].lambda == b.states[i].lambda);
        EXPECT_EQ(a.states[i].collisionBound, b.states[i].collisionBound);
    }
    ASSERT_EQ(a.controls.size(), b.controls.size());
    for (std::size_t i = 0; i < a.controls.size(); ++i)
    {
        ASSERT_EQ(a.controls[i].u.size(), b.controls[i].u.size());
        EXPECT_TRUE(a.controls[i].u == b.controls[i].u);
        EXPECT_EQ(a.controls[i].steps, b.controls[i].steps);
    }
    EXPECT_EQ(a.goalMissBound, b.goalMissBound);
    EXPECT_EQ(a.maxCollisionBound, b.maxCollisionBound);
    EXPECT_EQ(a.pathCollisionBound, b.pathCollisionBound);
    EXPECT_EQ(a.pathRisk, b.pathRisk);
    EXPECT_EQ(a.costHistory, b.costHistory);
}

/// The error message of planFromJson(\a json), or "" if it does not throw.
std::string parseError(const std::string &json)
{
    try
    {
        gbt::io::planFromJson(json);
    }
    catch (const std::runtime_error &e)
    {
        return e.what();
    }
    return "";
}

/// makePlan() as a JSON document, for editing.
nlohmann::json planDocument()
{
    return nlohmann::json::parse(gbt::io::planToJson(makePlan()));
}

std::filesystem::path tempPath(const std::string &name)
{
    return std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
}
} // namespace

TEST(PlanFile, RoundTripIsExact)
{
    const Plan plan = makePlan();
    const std::string json = gbt::io::planToJson(plan);
    expectSamePlan(plan, gbt::io::planFromJson(json));
    EXPECT_EQ(json, gbt::io::planToJson(gbt::io::planFromJson(json)));
}

TEST(PlanFile, KeysAndLayoutFollowTheDesign)
{
    Plan plan = makePlan();
    plan.tree.push_back({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)});
    const std::string json = gbt::io::planToJson(plan);
    const auto doc = nlohmann::ordered_json::parse(json);

    std::vector<std::string> keys;
    for (const auto &item : doc.items())
    {
        keys.push_back(item.key());
    }
    const std::vector<std::string> expected{"format_version",
                                            "provenance",
                                            "scene",
                                            "planner",
                                            "metric",
                                            "seed",
                                            "solved",
                                            "status",
                                            "p_safe",
                                            "checker",
                                            "time_to_first_solution",
                                            "planning_time",
                                            "cost",
                                            "iterations",
                                            "tree_size",
                                            "states",
                                            "controls",
                                            "goal_miss_bound",
                                            "max_collision_bound",
                                            "path_collision_bound",
                                            "miss_bound",
                                            "risk",
                                            "cost_history"};
    EXPECT_EQ(keys, expected);
    EXPECT_EQ(doc.find("tree"), doc.end());

    const auto &state = doc["states"][1];
    EXPECT_EQ(state["step"], 1);
    ASSERT_TRUE(state["sigma"].is_array());
    ASSERT_EQ(state["sigma"].size(), 2u);
    EXPECT_EQ(state["sigma"][0][1].get<double>(), plan.states[1].sigma(0, 1));
    EXPECT_EQ(state["sigma"][1][0].get<double>(), plan.states[1].sigma(1, 0));
    EXPECT_EQ(doc["controls"][0]["steps"], 1);
    EXPECT_EQ(doc["cost_history"][1][0].get<double>(), 1.5);

    // Pretty-printed, but numeric lists stay on one line.
    EXPECT_NE(json.find("\n  \"scene\": "), std::string::npos);
    EXPECT_NE(json.find("\"sigma\": [["), std::string::npos);
}

TEST(PlanFile, SolvedMeansAnExactSolutionAndVersionOneStillReads)
{
    // An approximate path is not solved (format 2); a version 1 file's "solved" meant "a path".
    const Plan approximate = makePlan(); // solved (a path), not exact
    auto doc = nlohmann::json::parse(gbt::io::planToJson(approximate));
    EXPECT_EQ(doc["format_version"], 2);
    EXPECT_EQ(doc["solved"], false);
    EXPECT_EQ(doc["status"], "approximate");
    EXPECT_EQ(doc.count("exact"), 0u);
    const Plan back = gbt::io::planFromJson(doc.dump());
    EXPECT_TRUE(back.solved);
    EXPECT_FALSE(back.exact);

    doc["solved"] = true; // contradicts "approximate"
    EXPECT_NE(parseError(doc.dump()).find("'solved'"), std::string::npos) << parseError(doc.dump());

    auto v1 = nlohmann::json::parse(gbt::io::planToJson(approximate));
    v1["format_version"] = 1;
    v1.erase("status");
    v1.erase("provenance");
    v1["solved"] = true;
    v1["exact"] = false;
    const Plan old = gbt::io::planFromJson(v1.dump());
    EXPECT_TRUE(old.solved);
    EXPECT_FALSE(old.exact);
}

TEST(PlanFile, ProvenanceRoundTrips)
{
    gbt::io::Provenance p;
    p.gbtVersion = "0.1.0";
    p.gitRevision = "abc123-dirty";
    p.scenePath = "/scenes/a.yaml";
    p.sceneHash = gbt::io::contentHash("scene text");
    p.dt = 0.1;
    p.stateLayout = {"x", "y", "vx", "vy"};
    gbt::io::Provenance back;
    gbt::io::planFromJson(gbt::io::planToJson(makePlan(), &p), &back);
    EXPECT_EQ(back.gbtVersion, p.gbtVersion);
    EXPECT_EQ(back.gitRevision, p.gitRevision);
    EXPECT_EQ(back.scenePath, p.scenePath);
    EXPECT_EQ(back.sceneHash, p.sceneHash);
    EXPECT_EQ(back.dt, p.dt);
    EXPECT_EQ(back.stateLayout, p.stateLayout);
    // Without one: "provenance": null, read back as empty.
    EXPECT_TRUE(nlohmann::json::parse(gbt::io::planToJson(makePlan()))["provenance"].is_null());
    gbt::io::planFromJson(gbt::io::planToJson(makePlan()), &back);
    EXPECT_TRUE(back.sceneHash.empty());
    // FNV-1a 64: the published test vectors ("" and "a").
    EXPECT_EQ(gbt::io::contentHash(""), "fnv1a64:cbf29ce484222325");
    EXPECT_EQ(gbt::io::contentHash("a"), "fnv1a64:af63dc4c8601ec8c");
}

TEST(PlanFile, NegativeTimeToFirstSolutionIsNull)
{
    Plan plan = makePlan();
    plan.timeToFirstSolution = -1.0;
    plan.cost = std::numeric_limits<double>::infinity();
    const std::string json = gbt::io::planToJson(plan);
    const auto doc = nlohmann::json::parse(json);
    EXPECT_TRUE(doc["time_to_first_solution"].is_null());
    EXPECT_TRUE(doc["cost"].is_null());
    const Plan back = gbt::io::planFromJson(json);
    EXPECT_EQ(back.timeToFirstSolution, -1.0);
    EXPECT_EQ(back.cost, std::numeric_limits<double>::infinity());
}

TEST(PlanFile, EmptyPlanRoundTrips)
{
    Plan plan;
    plan.scene = "empty";
    plan.solved = false;
    plan.cost = std::numeric_limits<double>::infinity();
    const Plan back = gbt::io::planFromJson(gbt::io::planToJson(plan));
    EXPECT_TRUE(back.states.empty());
    EXPECT_TRUE(back.controls.empty());
    EXPECT_TRUE(back.costHistory.empty());
    EXPECT_EQ(back.scene, "empty");
    EXPECT_FALSE(back.solved);
}

TEST(PlanFile, NonFiniteStateIsRefused)
{
    Plan plan = makePlan();
    plan.states[2].sigma(1, 0) = std::numeric_limits<double>::quiet_NaN();
    try
    {
        gbt::io::planToJson(plan);
        FAIL() << "expected an error";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_NE(std::string(e.what()).find("states[2].sigma"), std::string::npos) << e.what();
    }
}

TEST(PlanFile, WriteAndReadFile)
{
    const Plan plan = makePlan();
    const auto path = tempPath("gbt-plan.json");
    gbt::io::writePlan(plan, path.string());
    expectSamePlan(plan, gbt::io::readPlan(path.string()));
    std::filesystem::remove(path);
}

TEST(PlanFile, MissingKeyIsNamed)
{
    auto doc = planDocument();
    doc["states"][2].erase("sigma");
    EXPECT_EQ(parseError(doc.dump()), "plan file: missing key 'states[2].sigma'");

    doc = planDocument();
    doc.erase("tree_size");
    EXPECT_EQ(parseError(doc.dump()), "plan file: missing key 'tree_size'");

    doc = planDocument();
    doc["controls"][1].erase("steps");
    EXPECT_EQ(parseError(doc.dump()), "plan file: missing key 'controls[1].steps'");

    doc = planDocument();
    doc.erase("cost_history");
    EXPECT_TRUE(gbt::io::planFromJson(doc.dump()).costHistory.empty());
}

TEST(PlanFile, BadKeyIsNamed)
{
    auto doc = planDocument();
    doc["states"][1]["sigma"][1] = {1.0, 2.0, 3.0};
    EXPECT_NE(parseError(doc.dump()).find("'states[1].sigma[1]'"), std::string::npos) << parseError(doc.dump());

    doc = planDocument();
    doc["states"][0]["lambda"] = {{1.0}};
    EXPECT_NE(parseError(doc.dump()).find("'states[0].lambda'"), std::string::npos) << parseError(doc.dump());

    doc = planDocument();
    doc["states"][0]["mean"][1] = "x";
    EXPECT_NE(parseError(doc.dump()).find("'states[0].mean[1]'"), std::string::npos) << parseError(doc.dump());

    doc = planDocument();
    doc["seed"] = -1;
    EXPECT_NE(parseError(doc.dump()).find("'seed'"), std::string::npos) << parseError(doc.dump());

    doc = planDocument();
    doc["solved"] = 1;
    EXPECT_NE(parseError(doc.dump()).find("'solved'"), std::string::npos) << parseError(doc.dump());

    doc = planDocument();
    doc["controls"][0]["steps"] = 5;
    EXPECT_NE(parseError(doc.dump()).find("'controls'"), std::string::npos) << parseError(doc.dump());

    EXPECT_NE(parseError("{\"scene\": ").find("not valid JSON"), std::string::npos);
    EXPECT_NE(parseError("[1, 2]").find("object"), std::string::npos);
}

TEST(PlanFile, FileErrorsNameTheFile)
{
    const auto missingPath = tempPath("gbt-no-such-dir") / "plan.json";
    try
    {
        gbt::io::readPlan(missingPath.string());
        FAIL() << "expected an error";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_NE(std::string(e.what()).find(missingPath.string()), std::string::npos) << e.what();
    }
    try
    {
        gbt::io::writePlan(makePlan(), missingPath.string());
        FAIL() << "expected an error";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_NE(std::string(e.what()).find(missingPath.string()), std::string::npos) << e.what();
    }

    auto doc = planDocument();
    doc.erase("states");
    const auto path = tempPath("gbt-bad-plan.json");
    {
        std::ofstream out(path);
        out << doc.dump();
    }
    try
    {
        gbt::io::readPlan(path.string());
        FAIL() << "expected an error";
    }
    catch (const std::runtime_error &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find(path.string()), std::string::npos) << what;
        EXPECT_NE(what.find("missing key 'states'"), std::string::npos) << what;
    }
    std::filesystem::remove(path);
}
