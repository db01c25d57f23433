#include "gbt/sim/ClosedLoopSimulator.h"

#include "gbt/io/SceneProblem.h"

#include "gbt/geometry/CollisionWorld.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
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

/// The first d (2 or 3) values as a 3D point (z = 0 in 2D).
Eigen::Vector3d point3(const double *x, Eigen::Index d)
{
    return Eigen::Vector3d(x[0], x[1], d > 2 ? x[2] : 0.0);
}

/// Squared distance between the segments [p0, p1] and [q0, q1], either possibly a point (the
/// closest points of C. Ericson, Real-Time Collision Detection, section 5.1.9).
double segmentSegmentDistance2(const Eigen::Vector3d &p0, const Eigen::Vector3d &p1, const Eigen::Vector3d &q0,
                               const Eigen::Vector3d &q1)
{
    const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0.0, t = 0.0;
    if (a == 0.0)
        t = e > 0.0 ? std::clamp(f / e, 0.0, 1.0) : 0.0;
    else
    {
        const double c = d1.dot(r);
        if (e == 0.0)
            s = std::clamp(-c / a, 0.0, 1.0);
        else
        {
            const double b = d1.dot(d2), denom = a * e - b * b;
            s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0)
            {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            }
            else if (t > 1.0)
            {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return (p0 + s * d1 - q0 - t * d2).squaredNorm();
}

/// Twice the signed area of the triangle (a, b, c) in the plane.
double orient(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c)
{
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// True if the closed segments [a, b] and [c, d] of the plane cross properly (touching is left to
/// the distance test).
bool segmentsCross(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &c,
                   const Eigen::Vector2d &d)
{
    return orient(a, b, c) * orient(a, b, d) < 0.0 && orient(c, d, a) * orient(c, d, b) < 0.0;
}

/// Squared distance between the segment [a, b] and the axis-aligned box [lo, hi] (d values each).
/// The squared distance of a + t (b - a) is convex and quadratic between the t where a coordinate
/// meets a face plane: it is minimised exactly on each such interval.
double segmentBoxDistance2(const double *a, const double *b, const double *lo, const double *hi, Eigen::Index d)
{
    std::array<double, 8> ts{};
    std::size_t count = 0;
    ts[count++] = 0.0;
    ts[count++] = 1.0;
    for (Eigen::Index i = 0; i < d; ++i)
    {
        const double dir = b[i] - a[i];
        if (dir == 0.0)
            continue;
        for (const double plane : {lo[i], hi[i]})
        {
            const double t = (plane - a[i]) / dir;
            if (t > 0.0 && t < 1.0)
                ts[count++] = t;
        }
    }
    for (std::size_t k = 1; k < count; ++k) // insertion sort of at most 8 values
        for (std::size_t j = k; j > 0 && ts[j] < ts[j - 1]; --j)
            std::swap(ts[j], ts[j - 1]);
    auto distance2 = [&](double t)
    {
        double s = 0.0;
        for (Eigen::Index i = 0; i < d; ++i)
        {
            const double x = a[i] + t * (b[i] - a[i]);
            const double e = std::max({lo[i] - x, 0.0, x - hi[i]});
            s += e * e;
        }
        return s;
    };
    double best = std::min(distance2(0.0), distance2(1.0));
    for (std::size_t k = 0; k + 1 < count; ++k)
    {
        // On [t0, t1] every coordinate's excess is one affine function alpha + beta t (or 0).
        const double t0 = ts[k], t1 = ts[k + 1], mid = 0.5 * (t0 + t1);
        double bb = 0.0, ab = 0.0;
        for (Eigen::Index i = 0; i < d; ++i)
        {
            const double dir = b[i] - a[i], x = a[i] + mid * dir;
            if (x < lo[i])
            {
                bb += dir * dir;
                ab += (a[i] - lo[i]) * dir;
            }
            else if (x > hi[i])
            {
                bb += dir * dir;
                ab += (a[i] - hi[i]) * dir;
            }
        }
        best = std::min(best, distance2(bb > 0.0 ? std::clamp(-ab / bb, t0, t1) : mid));
    }
    return best;
}

/// True if the closed segment [a, b] meets the closed triangle (v0, v1, v2) (Moeller-Trumbore
/// with closed bounds; a segment in the triangle's plane is left to the distance test).
bool segmentCrossesTriangle(const Eigen::Vector3d &a, const Eigen::Vector3d &b, const Eigen::Vector3d &v0,
                            const Eigen::Vector3d &v1, const Eigen::Vector3d &v2)
{
    const Eigen::Vector3d dir = b - a, e1 = v1 - v0, e2 = v2 - v0;
    const Eigen::Vector3d p = dir.cross(e2);
    const double det = e1.dot(p);
    if (det == 0.0)
        return false;
    const Eigen::Vector3d s = a - v0;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0)
        return false;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det, t = e2.dot(q) / det;
    return v >= 0.0 && u + v <= 1.0 && t >= 0.0 && t <= 1.0;
}

/// True if the closed segment [a, b] (3D) meets the closed mesh's solid grown by its inflation:
/// it meets the solid at an end point or where it crosses the surface, and comes within the
/// inflation of the surface at an end point, across a triangle or at a triangle's edge (the
/// closest points of a segment and a triangle that do not meet lie at one of these).
bool segmentMeetsClosedMesh(const geometry::ClosedMesh &mesh, const double *a, const double *b)
{
    if (mesh.contains(a) || mesh.contains(b))
        return true;
    const double r2 = mesh.inflation() * mesh.inflation();
    const Eigen::Vector3d pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]);
    const auto &v = mesh.surface().vertices;
    for (const auto &t : mesh.surface().triangles)
    {
        const Eigen::Vector3d &v0 = v[t[0]], &v1 = v[t[1]], &v2 = v[t[2]];
        if (segmentCrossesTriangle(pa, pb, v0, v1, v2) || segmentSegmentDistance2(pa, pb, v0, v1) <= r2 ||
            segmentSegmentDistance2(pa, pb, v1, v2) <= r2 || segmentSegmentDistance2(pa, pb, v2, v0) <= r2)
            return true;
    }
    return false;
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

bool robotSweepTouches(const geometry::Region &region, const double *a, const double *b, double r)
{
    const double r2 = r * r;
    switch (region.kind)
    {
    case geometry::Region::Kind::Box:
        return segmentBoxDistance2(a, b, region.min.data(), region.max.data(), region.min.size()) <= r2;
    case geometry::Region::Kind::Ball:
    {
        const Eigen::Index d = region.center.size();
        const Eigen::Vector3d c = point3(region.center.data(), d);
        return segmentSegmentDistance2(point3(a, d), point3(b, d), c, c) <= (region.radius + r) * (region.radius + r);
    }
    case geometry::Region::Kind::Polygon:
    {
        if (region.contains(a) || region.contains(b))
            return true;
        // Both ends outside: the segment meets the grown polygon iff it crosses or comes within r
        // of an edge.
        const Eigen::Vector2d pa(a[0], a[1]), pb(b[0], b[1]);
        const auto &v = region.vertices;
        for (std::size_t i = 0; i < v.size(); ++i)
        {
            const Eigen::Vector2d &c = v[i], &e = v[(i + 1) % v.size()];
            if (segmentsCross(pa, pb, c, e) ||
                segmentSegmentDistance2(point3(a, 2), point3(b, 2), Eigen::Vector3d(c.x(), c.y(), 0.0),
                                        Eigen::Vector3d(e.x(), e.y(), 0.0)) <= r2)
                return true;
        }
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
    // Collisions and the goal miss are counted against the regions themselves: a region edited in
    // code after its factory checked it (a NaN corner contains nothing) is refused here.
    try
    {
        scene_.goal.validate();
    }
    catch (const std::invalid_argument &e)
    {
        throw std::invalid_argument(std::string("simulate: goal: ") + e.what());
    }
    for (std::size_t i = 0; i < scene_.obstacles.size(); ++i)
        try
        {
            if (!scene_.obstacles[i].isMesh)
                scene_.obstacles[i].region.validate();
        }
        catch (const std::invalid_argument &e)
        {
            throw std::invalid_argument("simulate: obstacles[" + std::to_string(i) + "]: " + e.what());
        }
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
        meshObstacles_ = io::sceneObstacles(meshes);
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
    // The segment between consecutive true positions, tested as the planner tests the segment
    // between consecutive means: exactly, with the robot radius, so that no thin obstacle is
    // jumped between steps.
    auto sweepCollides = [&](const double *a, const double *b)
    {
        for (const auto &o : scene_.obstacles)
            if (!o.isMesh && robotSweepTouches(o.region, a, b, scene_.robotRadius))
                return true;
        if (!meshObstacles_)
            return false;
        const geometry::CollisionWorld &world = meshObstacles_->world();
        for (std::size_t j = 0; j < meshObstacles_->size(); ++j)
            if (!meshObstacles_->coveredByClosedMesh(j) && world.segmentMeetsPart(j, a, b))
                return true;
        // A closed mesh's inflated parts contain its grown solid: the exact test only for
        // segments that meet one of them.
        for (const auto &m : meshObstacles_->closedMeshes())
            if (std::any_of(m.parts().begin(), m.parts().end(),
                            [&](std::size_t j) { return world.segmentMeetsPart(j, a, b); }) &&
                segmentMeetsClosedMesh(m, a, b))
                return true;
        return false;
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
        Vec x(n), xPrevious(n), xhat(n), xnom(n), u(sys.controlDim()), z(n), w(n), innovation;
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
            // Step k collides if its true position does, or the segment from step k - 1's.
            auto record = [&](std::size_t k)
            {
                if (collides(x.data()) || (k > 0 && sweepCollides(xPrevious.data(), x.data())))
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
                    xPrevious = x;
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
