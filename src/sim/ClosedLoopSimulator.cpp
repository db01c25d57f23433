#include "gbt/sim/ClosedLoopSimulator.h"

#include "gbt/planning/BeliefProblem.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

namespace gbt::sim
{
namespace
{
constexpr int kMax = 12;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;

double segmentDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

/// splitmix64: independent seeds for each rollout from one seed.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t i)
{
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (i + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/// Per-thread tallies.
struct Tally
{
    std::vector<std::size_t> stepHits;
    std::size_t pathHits{0};
    std::size_t goalMisses{0};
    Vec sum;
    Mat outer; // sum of (x_T - x_nominal_T)(x_T - x_nominal_T)^T
};
} // namespace

bool robotTouches(const geometry::Region &region, const double *x, double r)
{
    switch (region.kind)
    {
    case geometry::Region::Kind::Box:
    {
        double d2 = 0.0;
        for (Eigen::Index i = 0; i < region.min.size(); ++i)
        {
            const double e = std::max({region.min[i] - x[i], 0.0, x[i] - region.max[i]});
            d2 += e * e;
        }
        return d2 <= r * r;
    }
    case geometry::Region::Kind::Ball:
    {
        double d2 = 0.0;
        for (Eigen::Index i = 0; i < region.center.size(); ++i)
            d2 += (x[i] - region.center[i]) * (x[i] - region.center[i]);
        return d2 <= (region.radius + r) * (region.radius + r);
    }
    case geometry::Region::Kind::Polygon:
    {
        if (region.contains(x))
            return true;
        if (r <= 0.0)
            return false;
        const Eigen::Vector2d p(x[0], x[1]);
        const auto &v = region.vertices;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (segmentDistance(p, v[i], v[(i + 1) % v.size()]) <= r)
                return true;
        return false;
    }
    }
    return false;
}

ClosedLoopSimulator::ClosedLoopSimulator(io::Scene scene, planning::Plan plan)
  : scene_(std::move(scene)), plan_(std::move(plan))
{
    const unsigned n = scene_.system.stateDim();
    if (plan_.states.empty())
        throw std::invalid_argument("simulate: the plan has no states");
    if (n > static_cast<unsigned>(kMax) || scene_.system.controlDim() > static_cast<unsigned>(kMax) ||
        scene_.system.measurementDim() > static_cast<unsigned>(kMax))
        throw std::invalid_argument("simulate: state, control or measurement dimension above 12");
    std::size_t steps = 0;
    for (const auto &c : plan_.controls)
    {
        if (c.u.size() != static_cast<Eigen::Index>(scene_.system.controlDim()))
            throw std::invalid_argument("simulate: plan controls do not match the scene's system");
        steps += c.steps;
    }
    if (steps + 1 != plan_.states.size())
        throw std::invalid_argument("simulate: the plan's control steps do not add up to its states");
    for (const auto &s : plan_.states)
        if (s.mean.size() != static_cast<Eigen::Index>(n))
            throw std::invalid_argument("simulate: plan states do not match the scene's state dimension");
    if (!plan_.states.front().mean.isApprox(scene_.startMean, 1e-9))
        throw std::invalid_argument("simulate: the plan does not start at the scene's start mean");
    // The steps that count on a measurement: from the plan, or (plan files without the flags)
    // re-derived with the scene's measurement model from the predicted beliefs of the plan.
    measured_.assign(plan_.states.size(), 0);
    const model::MeasurementModel model(scene_.measurementRegions, scene_.measurementMargin);
    const auto &sys = scene_.system;
    const Eigen::MatrixXd F = sys.A - sys.B * sys.K;
    const unsigned d = scene_.workspaceDim();
    for (std::size_t k = 1; k < plan_.states.size(); ++k)
    {
        if (plan_.measurementsKnown)
        {
            measured_[k] = plan_.states[k].measured ? 1 : 0;
            continue;
        }
        const planning::PlanState &prev = plan_.states[k - 1];
        const Eigen::MatrixXd P = sys.A * prev.sigma * sys.A.transpose() + sys.Q + F * prev.lambda * F.transpose();
        const Eigen::MatrixXd Pw = P.topLeftCorner(d, d);
        measured_[k] = model.regionAt(plan_.states[k].mean.data(), Pw.data(), d) >= 0 ? 1 : 0;
    }
    // Mesh obstacles as the obstacles themselves where they are closed solids (point-in-mesh or
    // within the robot radius of the surface), as their sound fallback parts where they are open.
    io::Scene meshes = scene_;
    meshes.obstacles.clear();
    for (const auto &o : scene_.obstacles)
        if (o.isMesh)
            meshes.obstacles.push_back(o);
    if (!meshes.obstacles.empty())
        meshObstacles_ = planning::sceneObstacles(meshes);
}

SimulationReport ClosedLoopSimulator::run(const SimulationOptions &options) const
{
    const auto t0 = std::chrono::steady_clock::now();
    const auto &sys = scene_.system;
    const unsigned n = sys.stateDim(), d = scene_.workspaceDim();
    const std::size_t T = plan_.states.size();
    if (options.rollouts == 0)
        throw std::invalid_argument("simulate: need at least one rollout");

    const Mat A = sys.A, B = sys.B, C = sys.C, K = sys.K, Q = sys.Q;
    const Mat LQ = Eigen::LLT<Mat>(Q).matrixL();
    std::vector<Mat> LR;
    for (const auto &mr : scene_.measurementRegions)
        LR.emplace_back(Eigen::LLT<Mat>(Mat(mr.R)).matrixL());
    const Mat L0 = Eigen::LLT<Mat>(Mat(scene_.startCovariance)).matrixL();
    const Mat I = Mat::Identity(n, n);

    // The region giving R at the true position (smallest trace where regions overlap, as the
    // planner's MeasurementModel does), or -1.
    auto regionAt = [&](const double *x)
    {
        int best = -1;
        for (std::size_t k = 0; k < scene_.measurementRegions.size(); ++k)
        {
            const auto &mr = scene_.measurementRegions[k];
            if (mr.region.contains(x) &&
                (best < 0 || mr.R.trace() < scene_.measurementRegions[static_cast<std::size_t>(best)].R.trace()))
                best = static_cast<int>(k);
        }
        return best;
    };
    auto collides = [&](const double *x)
    {
        for (const auto &o : scene_.obstacles)
            if (!o.isMesh && robotTouches(o.region, x, scene_.robotRadius))
                return true;
        return meshObstacles_ && meshObstacles_->insideObstacle(x);
    };

    const unsigned threads =
        std::max(1u, std::min<unsigned>(options.threads ? options.threads : std::thread::hardware_concurrency(),
                                        static_cast<unsigned>(options.rollouts)));
    std::vector<Tally> tallies(threads);
    SimulationReport report;
    report.trajectories.resize(std::min(options.keepTrajectories, options.rollouts));

    auto worker = [&](unsigned t)
    {
        Tally &tally = tallies[t];
        tally.stepHits.assign(T, 0);
        tally.sum = Vec::Zero(n);
        tally.outer = Mat::Zero(n, n);
        Vec x(n), xhat(n), xnom(n), u(sys.controlDim()), z(n), w(n), innovation;
        Mat S(n, n);
        for (std::size_t r = t; r < options.rollouts; r += threads)
        {
            std::mt19937_64 rng(mixSeed(options.seed, r));
            std::normal_distribution<double> normal;
            auto gauss = [&](Eigen::Index k)
            {
                Vec g(k);
                for (Eigen::Index i = 0; i < k; ++i)
                    g[i] = normal(rng);
                return g;
            };
            xnom = plan_.states.front().mean;
            xhat = xnom;
            x = xnom + L0 * gauss(n);
            S = scene_.startCovariance;
            bool hit = false;
            auto record = [&](std::size_t k)
            {
                if (collides(x.data()))
                {
                    ++tally.stepHits[k];
                    hit = true;
                }
                if (r < report.trajectories.size())
                    report.trajectories[r].push_back(x.head(d));
            };
            record(0);
            std::size_t k = 0;
            for (const auto &c : plan_.controls)
                for (unsigned j = 0; j < c.steps; ++j)
                {
                    u = c.u - K * (xhat - xnom);
                    x = A * x + B * u + LQ * gauss(n);
                    xnom = A * xnom + B * c.u;
                    xhat = A * xhat + B * u;
                    S = A * S * A.transpose() + Q;
                    const int reg = measured_[k + 1] != 0 ? regionAt(x.data()) : -1;
                    if (reg >= 0)
                    {
                        const Mat &R = scene_.measurementRegions[static_cast<std::size_t>(reg)].R;
                        const Vec meas = C * x + LR[static_cast<std::size_t>(reg)] * gauss(C.rows());
                        const Mat Sinn = C * S * C.transpose() + R;
                        const Mat G = Eigen::LLT<Mat>(Sinn).solve(C * S).transpose();
                        xhat += G * (meas - C * xhat);
                        const Mat IGC = I - G * C;
                        S = IGC * S * IGC.transpose() + G * R * G.transpose();
                    }
                    record(++k);
                }
            if (hit)
                ++tally.pathHits;
            if (!scene_.goal.contains(x.data()))
                ++tally.goalMisses;
            const Vec e = x - plan_.states.back().mean;
            tally.sum += x;
            tally.outer += e * e.transpose();
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t)
        pool.emplace_back(worker, t);
    worker(0);
    for (auto &th : pool)
        th.join();

    std::vector<std::size_t> stepHits(T, 0);
    std::size_t pathHits = 0, goalMisses = 0;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd outer = Eigen::MatrixXd::Zero(n, n);
    for (const auto &tally : tallies)
    {
        for (std::size_t k = 0; k < T; ++k)
            stepHits[k] += tally.stepHits[k];
        pathHits += tally.pathHits;
        goalMisses += tally.goalMisses;
        sum += tally.sum;
        outer += tally.outer;
    }
    const auto N = options.rollouts;
    for (std::size_t k = 0; k < T; ++k)
    {
        StepStatistics s;
        s.step = static_cast<unsigned>(k);
        s.collision = risk::clopperPearson(stepHits[k], N, options.confidence);
        s.plannedBound = plan_.states[k].collisionBound;
        if (report.steps.empty() || s.collision.estimate > report.steps[report.worstStep].collision.estimate)
            report.worstStep = k;
        report.steps.push_back(s);
    }
    report.pathwise = risk::clopperPearson(pathHits, N, options.confidence);
    report.goalMiss = risk::clopperPearson(goalMisses, N, options.confidence);
    report.finalMean = sum / static_cast<double>(N);
    report.finalCovariance = outer / static_cast<double>(N);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return report;
}
} // namespace gbt::sim
