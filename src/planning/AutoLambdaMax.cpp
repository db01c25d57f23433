#include "gbt/planning/BeliefProblem.h"

#include "gbt/geometry/ConvexPolytope.h"
#include "gbt/risk/Checkers.h"
#include "gbt/risk/Gaussian.h"

#include <cmath>

namespace gbt::planning
{
Eigen::VectorXd autoLambdaMax(const io::Scene &scene, unsigned gridPerAxis)
{
    return autoLambdaMax(scene, std::make_shared<risk::ObstacleSet>(inflatedObstacleParts(scene), scene.workspaceDim()),
                         gridPerAxis);
}

Eigen::VectorXd autoLambdaMax(const io::Scene &scene, const risk::ObstacleSetPtr &obstacles, unsigned gridPerAxis)
{
    const unsigned d = scene.workspaceDim();
    const unsigned n = scene.system.stateDim();
    const double delta = 1.0 - scene.pSafe;
    const risk::SumOfBoundsChecker checker(obstacles, delta);
    const unsigned g = std::max(2u, d == 3 ? std::min(gridPerAxis, 21u) : gridPerAxis);
    const Eigen::VectorXd lo = scene.workspaceLower, hi = scene.workspaceUpper;

    // Grid of candidate means over the workspace (cell centres).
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
        if (!checker.obstacles()->containsPoint(x.data()))
            means.push_back(x);
    }

    constexpr double eps = 1e-6;
    auto safeSomewhere = [&](unsigned axis, double lambda)
    {
        risk::WorkspaceBelief b;
        b.P = risk::WorkspaceMatrix::Identity(d, d) * eps;
        b.P(axis, axis) = lambda;
        for (const auto &x : means)
        {
            b.mean = x;
            double bound = checker.collisionBound(b);
            // Leaving the workspace counts as a collision (each bound face is a halfspace).
            for (unsigned i = 0; i < d && bound <= delta; ++i)
            {
                const double s = std::sqrt(b.P(i, i));
                bound += risk::normalCdf((lo[i] - x[i]) / s) + risk::normalCdf((x[i] - hi[i]) / s);
            }
            if (bound <= delta)
                return true;
        }
        return false;
    };

    Eigen::VectorXd lambdaMax(n);
    for (unsigned axis = 0; axis < d; ++axis)
    {
        if (!safeSomewhere(axis, eps))
            throw io::SceneError(scene.sourcePath, "obstacles",
                                 "no mean in the workspace satisfies the chance constraint");
        double a = eps, b = (hi[axis] - lo[axis]) * (hi[axis] - lo[axis]);
        for (int k = 0; k < 60 && safeSomewhere(axis, b); ++k)
            b *= 2.0;
        for (int k = 0; k < 50 && b - a > 1e-3 * a; ++k)
        {
            const double mid = 0.5 * (a + b);
            (safeSomewhere(axis, mid) ? a : b) = mid;
        }
        lambdaMax[axis] = b;
    }
    // Other axes (velocities) cannot collide: the same rule against their own bounds, solved in
    // closed form at the centre of the interval: 2 Phi(-(w / 2) / sigma) = Delta.
    if (n > d)
    {
        const double z = risk::normalQuantile(1.0 - delta / 2.0);
        for (unsigned i = d; i < n; ++i)
        {
            const unsigned v = i - d;
            const double w = scene.velocityUpper.size() > v ? scene.velocityUpper[v] - scene.velocityLower[v] : 1.0;
            lambdaMax[i] = (w / (2.0 * z)) * (w / (2.0 * z));
        }
    }
    return lambdaMax;
}
} // namespace gbt::planning
