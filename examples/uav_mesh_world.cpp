// How a UAV stack embeds gbt: build the planning problem in code from a mesh map (no scene file),
// with a double-integrator model and a GPS region, plan, execute the plan with the stack's own
// Kalman filter and feedback law against a simulated vehicle, and re-plan (warm, reusing the tree)
// from the filter's current belief when the map gains an obstacle.
//
//   gbt_uav_mesh_world [--mesh FILE] [--time SECONDS] [--replan-time SECONDS] [--execute STEPS] [--seed S]
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/model/LinearSystem.h"
#include "gbt/planning/Replanner.h"

#include <CLI/CLI.hpp>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cstdio>
#include <iostream>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <random>

#ifndef GBT_SOURCE_DIR
#define GBT_SOURCE_DIR "."
#endif

namespace
{
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// The stack's world model: an L-shaped building from a mesh file, GPS above 8 m.
gbt::io::Scene makeScene(const std::string &mesh, double planningTime, std::uint32_t seed)
{
    gbt::io::Scene s;
    s.name = "uav_mesh_world";
    s.workspaceLower = Eigen::Vector3d(0, 0, 0);
    s.workspaceUpper = Eigen::Vector3d(60, 60, 25);
    s.robotRadius = 0.5;
    const double dt = 0.1;
    MatrixXd Q = MatrixXd::Zero(6, 6);
    Q.diagonal() << 0.0025, 0.0025, 0.0025, 0.01, 0.01, 0.01; // position and velocity noise per step
    s.system = gbt::model::doubleIntegrator(3, dt, Q, MatrixXd::Identity(6, 6), 0.1 * MatrixXd::Identity(3, 3));
    s.controlLower = VectorXd::Constant(3, -3.0); // acceleration bounds (m/s^2)
    s.controlUpper = VectorXd::Constant(3, 3.0);
    s.velocityLower = VectorXd::Constant(3, -5.0); // velocity bounds (m/s)
    s.velocityUpper = VectorXd::Constant(3, 5.0);
    s.minSteps = 1;
    s.maxSteps = 20;
    gbt::model::MeasurementRegion gps;
    gps.region = gbt::geometry::Region::box(Eigen::Vector3d(-1e3, -1e3, 8), Eigen::Vector3d(1e3, 1e3, 1e3));
    gps.R = 0.25 * MatrixXd::Identity(3, 3); // position fix, 0.5 m standard deviation
    s.measurementRegions.push_back(gps);
    gbt::io::ObstacleSpec building;
    building.isMesh = true;
    building.meshFile = mesh;
    building.placement.translation = Eigen::Vector3d(20, 15, 0);
    s.obstacles.push_back(building);
    s.startMean = VectorXd::Zero(6);
    s.startMean.head(3) << 5, 5, 10;
    s.startCovariance = 0.25 * MatrixXd::Identity(6, 6);
    s.goal = gbt::geometry::Region::ball(Eigen::Vector3d(50, 50, 10), 5.0);
    s.pSafe = 0.95;
    s.planner.name = "sst";
    s.planner.time = planningTime;
    s.planner.seed = seed;
    s.planner.samplingBias = 0.2;
    s.planner.lambdaLow = 0.1;
    s.planner.lambdaMax = (VectorXd(6) << 4, 4, 4, 1, 1, 1).finished();
    return s;
}

/// The stack's own estimator and controller: a Kalman filter with GPS inside the measurement
/// regions, and the feedback law u = u_nominal - K (x_hat - x_nominal) around the plan.
struct Vehicle
{
    VectorXd x;     // true state (simulated)
    VectorXd x_hat; // filter mean
    MatrixXd P;     // filter covariance (state frame)
};

void executeSteps(const gbt::io::Scene &s, const gbt::planning::Plan &plan, unsigned steps, Vehicle &v,
                  std::mt19937_64 &rng)
{
    const auto &sys = s.system;
    const Eigen::LLT<MatrixXd> qChol(sys.Q);
    std::normal_distribution<double> normal;
    auto noise = [&](const Eigen::LLT<MatrixXd> &chol, Eigen::Index n)
    {
        VectorXd z(n);
        for (Eigen::Index i = 0; i < n; ++i)
            z[i] = normal(rng);
        return VectorXd(chol.matrixL() * z);
    };
    unsigned k = 0;
    for (const auto &c : plan.controls)
        for (unsigned j = 0; j < c.steps && k < steps; ++j, ++k)
        {
            const VectorXd u = c.u - sys.K * (v.x_hat - plan.states[k].mean);
            v.x = sys.A * v.x + sys.B * u + noise(qChol, v.x.size());
            v.x_hat = sys.A * v.x_hat + sys.B * u;
            v.P = sys.A * v.P * sys.A.transpose() + sys.Q;
            for (const auto &region : s.measurementRegions)
                if (region.region.contains(v.x.data()))
                {
                    const Eigen::LLT<MatrixXd> rChol(region.R);
                    const VectorXd z = sys.C * v.x + noise(rChol, region.R.rows());
                    const MatrixXd S = sys.C * v.P * sys.C.transpose() + region.R;
                    const MatrixXd L = v.P * sys.C.transpose() * S.inverse();
                    v.x_hat += L * (z - sys.C * v.x_hat);
                    v.P = (MatrixXd::Identity(6, 6) - L * sys.C) * v.P;
                    break;
                }
        }
}
} // namespace

int main(int argc, char **argv)
{
    std::string mesh = std::string(GBT_SOURCE_DIR) + "/meshes/l_building.obj";
    double planningTime = 10.0, replanTime = 3.0;
    unsigned execute = 30;
    std::uint32_t seed = 1;
    CLI::App app{"A UAV stack embedding gbt: plan in a mesh world, execute, re-plan on a map update"};
    app.add_option("--mesh", mesh, "Building mesh (OBJ, STL, PLY, DAE, glTF)");
    app.add_option("--time", planningTime, "Initial planning time (s)");
    app.add_option("--replan-time", replanTime, "Re-planning time (s)");
    app.add_option("--execute", execute, "Steps executed before the map update");
    app.add_option("--seed", seed, "Random seed (planner and simulated vehicle)");
    CLI11_PARSE(app, argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);

    try
    {
        const gbt::io::Scene scene = makeScene(mesh, planningTime, seed);
        gbt::planning::Replanner replanner(gbt::io::problemDescription(scene));
        const gbt::planning::Plan plan = replanner.plan(planningTime);
        std::printf("initial plan: %s, cost %.1f m, %zu steps, max collision bound %.4f, goal miss bound %.4f\n",
                    plan.exact ? "exact" : "not found", plan.cost, plan.states.size(), plan.maxCollisionBound,
                    plan.goalMissBound);
        if (!plan.exact)
            return 3;

        // Execute with the stack's own filter; the true start is drawn from the start belief.
        std::mt19937_64 rng(seed);
        Vehicle v;
        v.x_hat = scene.startMean;
        v.P = scene.startCovariance;
        std::normal_distribution<double> normal;
        VectorXd w(6);
        for (auto &e : w)
            e = normal(rng);
        v.x = v.x_hat + Eigen::LLT<MatrixXd>(v.P).matrixL() * w;
        execute = std::min<unsigned>(execute, static_cast<unsigned>(plan.states.size() - 1));
        executeSteps(scene, plan, execute, v, rng);
        std::printf("executed %u steps: true position (%.2f, %.2f, %.2f), estimate (%.2f, %.2f, %.2f)\n", execute,
                    v.x[0], v.x[1], v.x[2], v.x_hat[0], v.x_hat[1], v.x_hat[2]);

        // Map update: a crane detected across the remaining path, 40 steps ahead.
        const std::size_t ahead = std::min<std::size_t>(execute + 40, plan.states.size() - 1);
        const Eigen::Vector3d c = plan.states[ahead].mean.head(3);
        gbt::io::ObstacleSpec crane;
        crane.region = gbt::geometry::Region::box(Eigen::Vector3d(c.x() - 1.5, c.y() - 1.5, 0),
                                                  Eigen::Vector3d(c.x() + 1.5, c.y() + 1.5, 25));
        replanner.addObstacle(gbt::io::obstacleSet(crane, scene.robotRadius, scene.workspaceDim()));
        std::printf("map update: obstacle %s\n", crane.region.describe().c_str());

        // Re-plan from the filter's belief: mean x_hat, Sigma = P, Lambda = 0 (the estimate is known now).
        ompl::base::ScopedState<> current(replanner.problem().beliefSpace());
        auto *b = current->as<gbt::belief::BeliefStateSpace::StateType>();
        Eigen::Map<VectorXd>(b->mean(), 6) = v.x_hat;
        b->setSigma(6, v.P);
        b->setLambda(6, MatrixXd::Zero(6, 6));
        const gbt::planning::ReplanResult r = replanner.replanFrom(current.get(), execute, replanTime, true);
        std::printf("re-plan (warm: kept %zu nodes, dropped %zu, reuse %.3f s): %s, first solution after %.3f s, "
                    "cost %.1f m, max collision bound %.4f\n",
                    r.keptNodes, r.droppedNodes, r.reuseSeconds, r.plan.exact ? "exact" : "not found",
                    r.timeToFirstSolution, r.plan.cost, r.plan.maxCollisionBound);
        return r.plan.exact ? 0 : 3;
    }
    catch (const gbt::io::SceneError &e)
    {
        std::cerr << "gbt_uav_mesh_world: error: " << e.what() << '\n';
        return 2;
    }
    catch (const std::exception &e)
    {
        std::cerr << "gbt_uav_mesh_world: error: " << e.what() << '\n';
        return 1;
    }
}
