// The documentation in docs/ against the code: every key an example scene or study uses is named
// in its format page, every key the plan writer emits is described by docs/plan.schema.json and
// docs/plan-format.md, written plans (a planned one included) satisfy the schema's required keys
// and types, and the worked example of the model "linear" plans.
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"
#include "support/Ompl.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path sourceDir()
{
    return fs::path(GBT_SOURCE_DIR);
}

std::string readText(const fs::path &path)
{
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << "cannot read " << path;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// The YAML files of a folder of the source tree, sorted.
std::vector<fs::path> yamlFiles(const fs::path &dir)
{
    std::vector<fs::path> files;
    for (const auto &entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".yaml")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

/// Every map key anywhere in \a node.
void collectKeys(const YAML::Node &node, std::set<std::string> &keys)
{
    if (node.IsMap())
        for (auto it = node.begin(); it != node.end(); ++it)
        {
            keys.insert(it->first.Scalar());
            collectKeys(it->second, keys);
        }
    else if (node.IsSequence())
        for (const auto &item : node)
            collectKeys(item, keys);
}

/// The keys of \a keys that \a doc does not name in backquotes, alone (`key`) or at the end of a
/// key path (`section.key`, `configs[i].key`).
std::vector<std::string> undocumented(const std::set<std::string> &keys, const std::string &doc)
{
    std::vector<std::string> missing;
    for (const std::string &k : keys)
        if (doc.find("`" + k + "`") == std::string::npos && doc.find("." + k + "`") == std::string::npos)
            missing.push_back(k);
    return missing;
}

std::string joined(const std::vector<std::string> &items)
{
    std::string s;
    for (const std::string &i : items)
        s += (s.empty() ? "" : ", ") + i;
    return s;
}

/// The subset of JSON Schema that docs/plan.schema.json uses: type (one or a list), enum,
/// minimum, maximum, required, properties, additionalProperties: false, items, minItems,
/// maxItems and local $ref ("#/$defs/name").
class SchemaCheck
{
public:
    explicit SchemaCheck(Json schema) : root_(std::move(schema)) {}

    /// The violations of \a doc, one line each ("states[2].sigma: expected type array").
    std::vector<std::string> errors(const Json &doc) const
    {
        std::vector<std::string> out;
        check(root_, doc, "", out);
        return out;
    }

private:
    const Json &resolve(const Json &schema) const
    {
        const auto ref = schema.find("$ref");
        if (ref == schema.end())
            return schema;
        const std::string target = ref->get<std::string>();
        if (target.rfind("#/", 0) != 0)
            throw std::invalid_argument("only local $ref are supported: " + target);
        return resolve(root_.at(Json::json_pointer(target.substr(1))));
    }

    static bool hasType(const Json &v, const std::string &type)
    {
        if (type == "null")
            return v.is_null();
        if (type == "boolean")
            return v.is_boolean();
        if (type == "integer")
            return v.is_number_integer();
        if (type == "number")
            return v.is_number();
        if (type == "string")
            return v.is_string();
        if (type == "array")
            return v.is_array();
        if (type == "object")
            return v.is_object();
        throw std::invalid_argument("unknown schema type " + type);
    }

    void check(const Json &schemaIn, const Json &v, const std::string &path, std::vector<std::string> &out) const
    {
        const Json &s = resolve(schemaIn);
        const std::string where = path.empty() ? "(top)" : path;
        if (s.contains("type"))
        {
            const Json types = s["type"].is_string() ? Json::array({s["type"]}) : s["type"];
            bool ok = false;
            for (const auto &t : types)
                ok = ok || hasType(v, t.get<std::string>());
            if (!ok)
            {
                out.push_back(where + ": expected type " + types.dump() + ", got " + v.dump());
                return;
            }
        }
        if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end())
            out.push_back(where + ": " + v.dump() + " is not one of " + s["enum"].dump());
        if (v.is_number())
        {
            if (s.contains("minimum") && v.get<double>() < s["minimum"].get<double>())
                out.push_back(where + ": " + v.dump() + " is below the minimum " + s["minimum"].dump());
            if (s.contains("maximum") && v.get<double>() > s["maximum"].get<double>())
                out.push_back(where + ": " + v.dump() + " is above the maximum " + s["maximum"].dump());
        }
        if (v.is_object())
        {
            for (const auto &r : s.value("required", Json::array()))
                if (!v.contains(r.get<std::string>()))
                    out.push_back(where + ": missing required key " + r.get<std::string>());
            const Json properties = s.value("properties", Json::object());
            for (const auto &item : v.items())
            {
                const std::string child = path.empty() ? item.key() : path + "." + item.key();
                if (properties.contains(item.key()))
                    check(properties[item.key()], item.value(), child, out);
                else if (s.value("additionalProperties", true) == false)
                    out.push_back(child + ": not described by the schema");
            }
        }
        if (v.is_array())
        {
            if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
                out.push_back(where + ": fewer than " + s["minItems"].dump() + " items");
            if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>())
                out.push_back(where + ": more than " + s["maxItems"].dump() + " items");
            if (s.contains("items"))
                for (std::size_t i = 0; i < v.size(); ++i)
                    check(s["items"], v[i], path + "[" + std::to_string(i) + "]", out);
        }
    }

    Json root_;
};

SchemaCheck planSchema()
{
    return SchemaCheck(Json::parse(readText(sourceDir() / "docs" / "plan.schema.json")));
}

/// A plan with every field set (n = 2, two steps).
gbt::planning::Plan fullPlan()
{
    gbt::planning::Plan plan;
    plan.scene = "docs";
    plan.planner = "sst";
    plan.metric = "wasserstein";
    plan.seed = 7;
    plan.solved = plan.exact = true;
    plan.checker = "sum_of_bounds";
    plan.timeToFirstSolution = 0.25;
    plan.planningTime = 1.0;
    plan.cost = 2.0;
    plan.iterations = 100;
    plan.treeSize = 10;
    for (unsigned k = 0; k < 3; ++k)
    {
        gbt::planning::PlanState s;
        s.step = k;
        s.mean = Eigen::Vector2d(k, k);
        s.sigma = Eigen::Matrix2d::Identity();
        s.lambda = Eigen::Matrix2d::Zero();
        s.collisionBound = 0.001 * k;
        plan.states.push_back(s);
    }
    plan.controls.push_back({Eigen::Vector2d(10.0, 10.0), 2});
    plan.goalMissBound = 0.01;
    plan.maxCollisionBound = 0.002;
    plan.pathCollisionBound = 0.003;
    plan.pathRisk = true;
    plan.costHistory = {{0.25, 3.0}, {0.5, 2.0}};
    return plan;
}

Json planJson(const gbt::planning::Plan &plan)
{
    gbt::io::Provenance p;
    p.gbtVersion = "0.1.0";
    p.gitRevision = "unknown";
    p.scenePath = "/docs/scene.yaml";
    p.sceneHash = gbt::io::contentHash("docs");
    p.dt = 0.1;
    p.stateLayout = {"x", "y"};
    return Json::parse(gbt::io::planToJson(plan, &p));
}
} // namespace

TEST(DocsTest, EveryExampleSceneKeyIsDocumented)
{
    const std::string doc = readText(sourceDir() / "docs" / "scene-format.md");
    const auto files = yamlFiles(sourceDir() / "examples" / "scenes");
    ASSERT_GE(files.size(), 10u);
    for (const fs::path &file : files)
    {
        SCOPED_TRACE(file.filename().string());
        std::set<std::string> keys;
        collectKeys(YAML::LoadFile(file.string()), keys);
        ASSERT_FALSE(keys.empty());
        EXPECT_EQ(undocumented(keys, doc), std::vector<std::string>{})
            << "keys used by " << file.filename() << " but not named in docs/scene-format.md";
        // Every value of system.model used by an example has its own section.
        const YAML::Node model = YAML::LoadFile(file.string())["system"]["model"];
        ASSERT_TRUE(model.IsScalar());
        EXPECT_NE(doc.find("### Model " + model.Scalar()), std::string::npos) << model.Scalar();
    }
}

TEST(DocsTest, EveryModelHasAnExampleScene)
{
    std::set<std::string> models;
    for (const fs::path &file : yamlFiles(sourceDir() / "examples" / "scenes"))
        models.insert(YAML::LoadFile(file.string())["system"]["model"].Scalar());
    const std::vector<std::string> registered = gbt::io::modelNames();
    EXPECT_EQ(models, std::set<std::string>(registered.begin(), registered.end()));
}

TEST(DocsTest, EveryExampleStudyKeyIsDocumented)
{
    const std::string doc = readText(sourceDir() / "docs" / "bench-format.md");
    const auto files = yamlFiles(sourceDir() / "examples" / "bench");
    ASSERT_FALSE(files.empty());
    for (const fs::path &file : files)
    {
        SCOPED_TRACE(file.filename().string());
        std::set<std::string> keys;
        collectKeys(YAML::LoadFile(file.string()), keys);
        EXPECT_EQ(undocumented(keys, doc), std::vector<std::string>{})
            << "keys used by " << file.filename() << " but not named in docs/bench-format.md";
    }
}

TEST(DocsTest, SchemaAndPlanFormatDescribeEveryWrittenKey)
{
    const Json schema = Json::parse(readText(sourceDir() / "docs" / "plan.schema.json"));
    const std::string doc = readText(sourceDir() / "docs" / "plan-format.md");
    const Json written = planJson(fullPlan());
    std::set<std::string> top, state, control, provenance;
    for (const auto &item : written.items())
        top.insert(item.key());
    for (const auto &item : written["provenance"].items())
        provenance.insert(item.key());
    for (const auto &item : written["states"][0].items())
        state.insert(item.key());
    for (const auto &item : written["controls"][0].items())
        control.insert(item.key());

    auto keysOf = [](const Json &properties)
    {
        std::set<std::string> keys;
        for (const auto &item : properties.items())
            keys.insert(item.key());
        return keys;
    };
    EXPECT_EQ(keysOf(schema["properties"]), top);
    EXPECT_EQ(keysOf(schema["$defs"]["state"]["properties"]), state);
    EXPECT_EQ(keysOf(schema["$defs"]["control"]["properties"]), control);
    EXPECT_EQ(keysOf(schema["properties"]["provenance"]["properties"]), provenance);
    EXPECT_EQ(schema["properties"]["provenance"]["required"].get<std::set<std::string>>(), provenance);
    // Every key the writer emits is written, so every one is required.
    EXPECT_EQ(schema["required"].get<std::set<std::string>>(), top);
    EXPECT_EQ(schema["$defs"]["state"]["required"].get<std::set<std::string>>(), state);

    for (const auto *keys : {&top, &state, &control, &provenance})
        EXPECT_EQ(undocumented(*keys, doc), std::vector<std::string>{}) << "not described in docs/plan-format.md";
    EXPECT_EQ(written["format_version"], 2);
}

TEST(DocsTest, SchemaCheckFindsViolations)
{
    // The check must be able to fail: a missing key, a wrong type, an undescribed key, a value
    // outside its enum and a malformed nested entry are all reported.
    const SchemaCheck check = planSchema();
    Json doc = planJson(fullPlan());
    ASSERT_EQ(check.errors(doc), std::vector<std::string>{});

    Json bad = doc;
    bad.erase("path_collision_bound");
    EXPECT_EQ(check.errors(bad), std::vector<std::string>{"(top): missing required key path_collision_bound"});
    bad = doc;
    bad["solved"] = 1;
    EXPECT_EQ(check.errors(bad).size(), 1u);
    bad = doc;
    bad["per_step_miss_bound"] = 0.1;
    EXPECT_EQ(check.errors(bad), std::vector<std::string>{"per_step_miss_bound: not described by the schema"});
    bad = doc;
    bad["risk"] = "pathwise";
    EXPECT_EQ(check.errors(bad).size(), 1u);
    bad = doc;
    bad["states"][1]["sigma"][0][1] = "x";
    EXPECT_EQ(check.errors(bad),
              std::vector<std::string>{"states[1].sigma[0][1]: expected type [\"number\"], got \"x\""});
    bad = doc;
    bad["cost_history"][0] = {1.0};
    EXPECT_EQ(check.errors(bad).size(), 1u);
    bad = doc;
    bad["format_version"] = 3;
    EXPECT_EQ(check.errors(bad).size(), 1u);
}

TEST(DocsTest, WrittenPlansMatchTheSchema)
{
    const SchemaCheck check = planSchema();
    EXPECT_EQ(check.errors(planJson(fullPlan())), std::vector<std::string>{});

    // An unsolved run: no states, non-finite summary numbers written as null.
    gbt::planning::Plan empty;
    empty.scene = "empty";
    empty.checker = "blackmore";
    empty.metric = "euclidean";
    empty.cost = std::numeric_limits<double>::infinity();
    empty.timeToFirstSolution = -1.0;
    empty.goalMissBound = std::numeric_limits<double>::quiet_NaN();
    const Json emptyJson = planJson(empty);
    EXPECT_TRUE(emptyJson["cost"].is_null());
    EXPECT_EQ(check.errors(emptyJson), std::vector<std::string>{});
}

TEST(DocsTest, PlanWithoutFormatVersionIsRead)
{
    // A plan without format_version is a version 1 plan: "exact", no "status".
    Json doc = planJson(fullPlan());
    doc.erase("format_version");
    doc.erase("status");
    doc["exact"] = doc["solved"];
    EXPECT_EQ(gbt::io::planFromJson(doc.dump()).scene, "docs");
    doc["format_version"] = 3;
    try
    {
        gbt::io::planFromJson(doc.dump());
        FAIL() << "a newer format version must be refused";
    }
    catch (const std::runtime_error &e)
    {
        EXPECT_NE(std::string(e.what()).find("format_version"), std::string::npos) << e.what();
    }
}

TEST(DocsTest, LinearExampleScenePlansAndItsPlanMatchesTheSchema)
{
    // The worked example of docs/scene-format.md ("Model linear"): the matrices parse, the closed
    // loop is the one the page computes, and belief-SST solves the scene.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const gbt::io::Scene scene = gbt::io::loadScene((sourceDir() / "examples" / "scenes" / "linear_lag.yaml").string());
    EXPECT_EQ(scene.system.model, "linear");
    EXPECT_EQ(scene.system.stateDim(), 4u);
    EXPECT_EQ(scene.system.measurementDim(), 2u);
    EXPECT_NEAR(scene.system.closedLoopSpectralRadius(), 0.9145, 1e-3);

    gbt::test::reseedOmpl(scene.planner.seed);
    gbt::planning::BeliefProblem problem(gbt::io::problemDescription(scene));
    // Iteration-limited, so repeatable with the seed (a 30 s run of `gbt plan` on it made 10 600
    // iterations and had its first solution after 0.8 s of them).
    const gbt::planning::Plan plan = problem.solve(600.0, {}, 3000);
    EXPECT_TRUE(plan.exact) << plan.iterations << " iterations";
    EXPECT_EQ(planSchema().errors(planJson(plan)), std::vector<std::string>{});
}

TEST(DocsTest, ProductDocsNameNothingOutsideTheRepository)
{
    // Documentation, README and examples are read by users who have only the repository.
    const std::vector<std::string> forbidden{"../sha"
                                             "red",
                                             "/wo"
                                             "rk/",
                                             "DES"
                                             "IGN.md"};
    std::vector<fs::path> files{sourceDir() / "README.md"};
    for (const fs::path dir :
         {sourceDir() / "docs", sourceDir() / "examples" / "scenes", sourceDir() / "examples" / "bench"})
        for (const auto &entry : fs::directory_iterator(dir))
            files.push_back(entry.path());
    for (const fs::path &file : files)
    {
        const std::string text = readText(file);
        for (const std::string &f : forbidden)
            EXPECT_EQ(text.find(f), std::string::npos) << file << " names " << f;
    }
}
