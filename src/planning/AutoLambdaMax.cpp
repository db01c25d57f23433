#include "gbt/planning/BeliefProblem.h"

#include "gbt/geometry/CollisionWorld.h"
#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/planning/SetupError.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"

#include <cmath>

namespace gbt::planning
{
namespace
{
/// Relative tolerance of the bisection: the lambda returned is at most this factor above the
/// smallest unsafe one.
constexpr double kRelativeTolerance = 1e-3;
/// The variance on the axes not bisected.
constexpr double kEps = 1e-6;
/// Doublings of the initial bracket at most (for a world that allows more than its range squared).
constexpr int kMaxDoublings = 60;

/// Bisection steps in log space from the bracket [a, b] to b / a <= 1 + kRelativeTolerance.
std::size_t bisectionSteps(double a, double b)
{
    const double r = std::log(b / a) / std::log1p(kRelativeTolerance);
    return r <= 1.0 ? 0 : static_cast<std::size_t>(std::ceil(std::log2(r)));
}

/// True if x_W lies in some part: the parts whose box holds x, from the culling world.
bool inSomePart(const geometry::ObstacleSet &obstacles, const double *x)
{
    const unsigned d = obstacles.dimension();
    return !obstacles.world().forEachOverlap(x, x,
                                             [&](std::size_t j)
                                             {
                                                 for (std::size_t f = obstacles.faceBegin(j);
                                                      f < obstacles.faceBegin(j + 1); ++f)
                                                 {
                                                     const double *a = obstacles.normal(f);
                                                     double ax = 0.0;
                                                     for (unsigned k = 0; k < d; ++k)
                                                         ax += a[k] * x[k];
                                                     if (ax > obstacles.offset(f))
                                                         return true; // outside part j: go on
                                                 }
                                                 return false; // inside part j: stop
                                             });
}
} // namespace

Eigen::VectorXd autoLambdaMax(const problem::ProblemDescription &problem, unsigned gridPerAxis)
{
    return autoLambdaMax(problem, problem.obstacleSet(), gridPerAxis);
}

Eigen::VectorXd autoLambdaMax(const problem::ProblemDescription &problem, const geometry::ObstacleSetPtr &obstacles,
                              unsigned gridPerAxis, const util::ProgressSink &progress)
{
    const unsigned d = problem.workspaceDim();
    const unsigned n = problem.system.stateDim();
    const double delta = 1.0 - problem.chance.pSafe;
    // The planner's own sum_of_bounds checker: culled through the obstacle set's CollisionWorld in
    // worlds of risk::CheckerOptions::kDefaultCullingMinParts parts or more, so that a check costs
    // O(log N + parts near the belief), not O(N).
    const risk::ChanceCheckerPtr checker = risk::makeChecker("sum_of_bounds", obstacles, delta);
    const unsigned g = std::max(2u, d == 3 ? std::min(gridPerAxis, 21u) : gridPerAxis);
    const Eigen::VectorXd lo = problem.workspaceLower, hi = problem.workspaceUpper;

    // Grid of candidate means over the workspace (cell centres), outside every part.
    std::vector<risk::WorkspaceVector> means;
    const unsigned total = d == 2 ? g * g : g * g * g;
    for (unsigned k = 0; k < total; ++k)
    {
        risk::WorkspaceVector x(d);
        unsigned r = k;
        for (unsigned i = 0; i < d; ++i)
        {
            x[i] = lo[i] + (hi[i] - lo[i]) * ((r % g) + 0.5) / g;
            r /= g;
        }
        if (obstacles->size() == 0 || !inSomePart(*obstacles, x.data()))
            means.push_back(x);
    }

    // A mean found safe is tried first next time: bisection asks about nearby lambdas, and a mean
    // safe for one is usually safe for the next, so a safe answer costs one check.
    std::size_t lastSafe = 0;
    auto safeSomewhere = [&](unsigned axis, double lambda)
    {
        risk::WorkspaceBelief b;
        b.P = risk::WorkspaceMatrix::Identity(d, d) * kEps;
        b.P(axis, axis) = lambda;
        for (std::size_t t = 0; t < means.size(); ++t)
        {
            const std::size_t m = t == 0 ? lastSafe : (t <= lastSafe ? t - 1 : t);
            const auto &x = means[m];
            b.mean = x;
            // Leaving the workspace counts as a collision (each bound face is a halfspace); it is
            // cheap, so it is summed first and the obstacles are checked only if it leaves room.
            double bound = 0.0;
            for (unsigned i = 0; i < d && bound <= delta; ++i)
            {
                const double s = std::sqrt(b.P(i, i));
                bound += risk::normalCdf((lo[i] - x[i]) / s) + risk::normalCdf((x[i] - hi[i]) / s);
            }
            if (bound > delta)
                continue;
            bound += checker->collisionBound(b);
            if (bound <= delta)
            {
                lastSafe = m;
                return true;
            }
        }
        return false;
    };

    // Progress in bisection steps: one check at eps, then log-space bisection of [eps, range^2].
    std::size_t steps = 0;
    for (unsigned axis = 0; axis < d; ++axis)
        steps += 1 + bisectionSteps(kEps, (hi[axis] - lo[axis]) * (hi[axis] - lo[axis]));
    util::Progress report("lambda_max auto", steps, progress, "bisection steps");

    Eigen::VectorXd lambdaMax(n);
    for (unsigned axis = 0; axis < d; ++axis)
    {
        if (!safeSomewhere(axis, kEps))
            throw SetupError("obstacles", "no mean in the workspace satisfies the chance constraint");
        report.advance();
        double a = kEps, b = (hi[axis] - lo[axis]) * (hi[axis] - lo[axis]);
        for (int k = 0; k < kMaxDoublings && safeSomewhere(axis, b); ++k)
        {
            a = b;
            b *= 2.0;
        }
        // Invariant: a safe, b unsafe; geometric midpoints, since lambda spans orders of magnitude.
        while (b > a * (1.0 + kRelativeTolerance))
        {
            const double mid = std::sqrt(a * b);
            (safeSomewhere(axis, mid) ? a : b) = mid;
            report.advance();
        }
        lambdaMax[axis] = b;
    }
    report.finish();
    // Other axes (velocities) cannot collide: the same rule against their own bounds, solved in
    // closed form at the centre of the interval: 2 Phi(-(w / 2) / sigma) = Delta.
    if (n > d)
    {
        const double z = risk::normalQuantile(1.0 - delta / 2.0);
        for (unsigned i = d; i < n; ++i)
        {
            const unsigned v = i - d;
            const double w =
                problem.velocityUpper.size() > v ? problem.velocityUpper[v] - problem.velocityLower[v] : 1.0;
            lambdaMax[i] = (w / (2.0 * z)) * (w / (2.0 * z));
        }
    }
    return lambdaMax;
}
} // namespace gbt::planning
