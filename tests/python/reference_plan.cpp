// The C++ side of the Python plan-equality test (tests/python/test_cli_equivalence.py): the planning
// steps of `gbt plan` (load the scene, seed OMPL with the scene's seed when positive, build the
// problem, solve) with an iteration limit, which the CLI does not offer. Writes the plan file and
// prints "iterations seconds" of the solve.
// Usage: gbt_python_reference SCENE ITERATIONS PLAN.json [SEED]
#include "gbt/io/PlanFile.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/planning/BeliefProblem.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <string>

int main(int argc, char **argv)
{
    if (argc < 4 || argc > 5)
    {
        std::fprintf(stderr, "usage: %s SCENE ITERATIONS PLAN.json [SEED]\n", argv[0]);
        return 2;
    }
    try
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        gbt::io::Scene scene = gbt::io::loadScene(argv[1]);
        if (argc == 5)
            scene.planner.seed = static_cast<std::uint32_t>(std::stoul(argv[4]));
        if (scene.planner.seed > 0)
            ompl::RNG::setSeed(scene.planner.seed);
        gbt::planning::BeliefProblem problem(gbt::io::problemDescription(scene));
        const auto t0 = std::chrono::steady_clock::now();
        const gbt::planning::Plan plan = problem.solve(scene.planner.time, {}, std::stoull(argv[2]));
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        gbt::io::writePlan(plan, argv[3]);
        std::printf("%llu %.6f\n", plan.iterations, seconds);
        return 0;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "gbt_python_reference: %s\n", e.what());
        return 1;
    }
}
