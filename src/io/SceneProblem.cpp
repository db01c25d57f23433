#include "gbt/io/SceneProblem.h"

#include "gbt/geometry/DecompositionCache.h"
#include "gbt/util/Progress.h"

#include <cmath>
#include <ompl/util/Console.h>
#include <sstream>

namespace gbt::io
{
namespace
{
/// The repair options of a mesh obstacle, with progress on the console.
geometry::RepairOptions repairOptions(const ObstacleSpec &obstacle)
{
    geometry::RepairOptions repair = obstacle.repair;
    repair.progress = util::omplProgressSink();
    return repair;
}

/// The decomposition options of a mesh obstacle, with progress on the console.
geometry::DecompositionOptions decompositionOptions(const ObstacleSpec &obstacle)
{
    geometry::DecompositionOptions options = obstacle.decomposition;
    options.progress = util::omplProgressSink();
    return options;
}

/// Logs what loading and repairing a mesh obstacle did.
void logRepair(const ObstacleSpec &obstacle, const geometry::TriangleMesh &mesh, const geometry::RepairReport &report,
               bool hit)
{
    std::size_t repaired = 0, closed = 0;
    for (std::size_t c = 0; c < report.components.size(); ++c)
    {
        const geometry::ComponentRepair &r = report.components[c];
        repaired += r.summary() != "none" ? 1 : 0;
        closed += r.closed ? 1 : 0;
        if (r.summary() != "none")
            OMPL_DEBUG("gbt: %s component %zu repaired: %s", obstacle.meshFile.c_str(), c, r.summary().c_str());
    }
    OMPL_INFORM("gbt: %s: %zu triangles, %zu components (%zu closed, %zu repaired) in %.3f s%s",
                obstacle.meshFile.c_str(), mesh.triangles.size(), report.components.size(), closed, repaired,
                report.seconds, hit ? " (cached)" : "");
}
} // namespace

std::vector<geometry::ConvexPolytope> obstacleParts(const ObstacleSpec &obstacle, const geometry::CacheSettings &cache)
{
    if (!obstacle.isMesh)
        return geometry::convexParts(obstacle.region, true);
    geometry::DecompositionCache store(cache);
    bool hit = false;
    if (obstacle.footprint)
    {
        geometry::FootprintOptions footprint;
        footprint.minThickness = obstacle.decomposition.minThickness;
        const geometry::MeshFootprint f =
            store.footprintFile(obstacle.meshFile, obstacle.placement, repairOptions(obstacle), footprint, &hit);
        logRepair(obstacle, f.mesh, f.repair, hit);
        OMPL_INFORM("gbt: %s: footprint %s%s", obstacle.meshFile.c_str(), f.footprint.report.summary().c_str(),
                    hit ? " (cached)" : "");
        return f.footprint.parts;
    }
    const geometry::MeshDecomposition m = store.decomposeFile(
        obstacle.meshFile, obstacle.placement, repairOptions(obstacle), decompositionOptions(obstacle), &hit);
    logRepair(obstacle, m.mesh, m.repair, hit);
    const geometry::Decomposition &d = m.decomposition;
    for (std::size_t c = 0; c < d.components.size(); ++c)
        OMPL_DEBUG("gbt: %s component %zu: %zu triangles, %s, %zu parts", obstacle.meshFile.c_str(), c,
                   d.components[c].triangles, d.components[c].method.c_str(), d.components[c].parts);
    OMPL_INFORM("gbt: %s: %zu convex parts from %zu components in %.3f s%s", obstacle.meshFile.c_str(), d.parts.size(),
                d.components.size(), d.seconds, hit ? " (cached)" : "");
    return d.parts;
}

namespace
{
/// Runs \a f, reporting a broken mesh or region as a scene error at obstacles[k].
template <typename F> auto atObstacle(const Scene &scene, std::size_t k, F &&f)
{
    try
    {
        return f();
    }
    catch (const geometry::MeshError &e)
    {
        throw SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "].mesh", e.what());
    }
    catch (const std::invalid_argument &e)
    {
        throw SceneError(scene.sourcePath, "obstacles[" + std::to_string(k) + "]", e.what());
    }
}

/// Runs \a f, reporting a malformed region or noise (std::invalid_argument) as a scene error at \a key.
template <typename F> auto atKey(const Scene &scene, const std::string &key, F &&f)
{
    try
    {
        return f();
    }
    catch (const std::invalid_argument &e)
    {
        throw SceneError(scene.sourcePath, key, e.what());
    }
}
} // namespace

std::vector<geometry::ConvexPolytope> inflatedObstacleParts(const Scene &scene)
{
    std::vector<geometry::ConvexPolytope> parts;
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
        atObstacle(scene, k,
                   [&]
                   {
                       for (const auto &p : obstacleParts(scene.obstacles[k]))
                           parts.push_back(p.inflated(scene.robotRadius));
                   });
    return parts;
}

geometry::ObstacleSetPtr obstacleSet(const ObstacleSpec &obstacle, double robotRadius, unsigned dimension)
{
    std::vector<geometry::ConvexPolytope> parts;
    std::vector<geometry::ClosedMesh> closed;
    if (!obstacle.isMesh || obstacle.footprint)
    {
        // A region, or (2D) a mesh footprint's convex parts through the cache: no solid to test against.
        for (const auto &p : obstacle.isMesh ? obstacleParts(obstacle) : geometry::convexParts(obstacle.region, true))
            parts.push_back(p.inflated(robotRadius));
        return std::make_shared<geometry::ObstacleSet>(std::move(parts), dimension, std::move(closed));
    }
    bool hit = false;
    const geometry::MeshDecomposition m = geometry::DecompositionCache().decomposeFile(
        obstacle.meshFile, obstacle.placement, repairOptions(obstacle), decompositionOptions(obstacle), &hit);
    logRepair(obstacle, m.mesh, m.repair, hit);
    const geometry::Decomposition &d = m.decomposition;
    const std::vector<geometry::TriangleMesh> components = m.mesh.components();
    std::size_t next = 0;
    for (std::size_t c = 0; c < d.components.size() && c < components.size(); ++c)
    {
        std::vector<std::size_t> covered(d.components[c].parts);
        for (auto &j : covered)
            j = next++;
        if (d.components[c].closed)
            closed.emplace_back(components[c], robotRadius, std::move(covered));
    }
    for (const auto &p : d.parts)
        parts.push_back(p.inflated(robotRadius));
    OMPL_INFORM("gbt: %s: %zu convex parts from %zu components in %.3f s%s", obstacle.meshFile.c_str(), d.parts.size(),
                d.components.size(), d.seconds, hit ? " (cached)" : "");
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), dimension, std::move(closed));
}

std::vector<geometry::ObstacleSetPtr> sceneObstacleSets(const Scene &scene)
{
    std::vector<geometry::ObstacleSetPtr> sets;
    for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
        sets.push_back(atObstacle(
            scene, k, [&] { return obstacleSet(scene.obstacles[k], scene.robotRadius, scene.workspaceDim()); }));
    return sets;
}

geometry::ObstacleSetPtr sceneObstacles(const Scene &scene)
{
    return problem::joinObstacles(sceneObstacleSets(scene), scene.workspaceDim());
}

namespace
{
std::string numberText(double v)
{
    std::ostringstream out;
    out << v;
    return out.str();
}

/// The goal region as the one convex polytope planning uses (a ball as its inscribed polytope),
/// or a SceneError at the goal's key: a ball's radius or centre, a box, a polygon.
geometry::ConvexPolytope goalPolytope(const Scene &scene)
{
    const geometry::Region &goal = scene.goal;
    std::string key = "goal";
    switch (goal.kind)
    {
    case geometry::Region::Kind::Ball:
        if (!goal.center.allFinite())
            throw SceneError(scene.sourcePath, "goal.ball.center", "not finite");
        if (!(goal.radius > 0.0) || !std::isfinite(goal.radius))
            throw SceneError(scene.sourcePath, "goal.ball.radius",
                             "must be a positive finite number (got " + numberText(goal.radius) + ")");
        key = "goal.ball.radius";
        break;
    case geometry::Region::Kind::Box:
        if (!goal.min.allFinite() || !goal.max.allFinite())
            throw SceneError(scene.sourcePath, "goal.box", "not finite");
        key = "goal.box";
        break;
    case geometry::Region::Kind::Polygon:
        for (const auto &v : goal.vertices)
            if (!v.allFinite())
                throw SceneError(scene.sourcePath, "goal.polygon", "a vertex is not finite");
        key = "goal.polygon";
        break;
    }
    std::vector<geometry::ConvexPolytope> parts;
    try
    {
        parts = geometry::convexParts(goal, false);
    }
    catch (const std::invalid_argument &e)
    {
        if (goal.kind == geometry::Region::Kind::Ball)
            throw SceneError(scene.sourcePath, key,
                             "the radius " + numberText(goal.radius) +
                                 " is too small for the centre's magnitude: the ball's inscribed polytope, which "
                                 "planning uses as the goal, has no extent in double precision (" +
                                 e.what() + ")");
        throw SceneError(scene.sourcePath, key, e.what());
    }
    if (parts.size() != 1)
        throw SceneError(scene.sourcePath, "goal", "the goal must be convex (a box, convex polygon or ball)");
    return parts.front();
}
} // namespace

problem::ProblemDescription problemDescription(const Scene &scene)
{
    if (!(scene.robotRadius >= 0.0) || !std::isfinite(scene.robotRadius))
        throw SceneError(scene.sourcePath, "robot.radius",
                         "must be a non-negative finite number (got " + numberText(scene.robotRadius) + ")");
    problem::ProblemDescription p;
    p.name = scene.name;
    p.workspaceLower = scene.workspaceLower;
    p.workspaceUpper = scene.workspaceUpper;
    p.velocityLower = scene.velocityLower;
    p.velocityUpper = scene.velocityUpper;
    p.system = scene.system;
    p.controlLower = scene.controlLower;
    p.controlUpper = scene.controlUpper;
    p.minSteps = scene.minSteps;
    p.maxSteps = scene.maxSteps;
    p.minSpeed = scene.minSpeed;
    p.obstacles = sceneObstacleSets(scene);
    for (std::size_t k = 0; k < scene.measurementRegions.size(); ++k)
    {
        const std::string key = "measurement_regions[" + std::to_string(k) + "]";
        atKey(scene, key, [&] { scene.measurementRegions[k].region.validate(); });
        atKey(scene, key + ".noise", [&] { model::validateNoise(scene.measurementRegions[k].R); });
    }
    p.measurements = std::make_shared<model::MeasurementModel>(scene.measurementRegions, scene.measurementMargin);
    p.startMean = scene.startMean;
    p.startCovariance = scene.startCovariance;
    p.goal = goalPolytope(scene);
    p.chance.pSafe = scene.pSafe;
    p.chance.checker = scene.checker;
    p.chance.pathRisk = scene.pathRisk;
    p.planner = scene.planner;
    return p;
}
} // namespace gbt::io
