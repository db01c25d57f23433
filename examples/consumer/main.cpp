/// \file main.cpp
/// \brief Embedding example: load a scene, build the belief planning problem, plan with an
/// iteration limit and print the result. Usage: gbt_consumer <scene.yaml> [iterations].
#include <gbt/io/Scene.h>
#include <gbt/io/SceneProblem.h>
#include <gbt/planning/BeliefProblem.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3)
    {
        std::cerr << "usage: " << argv[0] << " <scene.yaml> [iterations]\n";
        return 2;
    }
    try
    {
        const unsigned long long iterations = argc == 3 ? std::stoull(argv[2]) : 5000ULL;
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        const gbt::io::Scene scene = gbt::io::loadScene(argv[1]);
        // Seed before the problem is built: an iteration-limited run is then repeatable.
        ompl::RNG::setSeed(scene.planner.seed);
        gbt::planning::BeliefProblem problem(gbt::io::problemDescription(scene));
        const gbt::planning::Plan plan = problem.solve(scene.planner.time, {}, iterations);
        std::cout << "scene " << plan.scene << ": " << (plan.exact ? "solved" : "not solved") << ", cost " << plan.cost
                  << ", " << plan.iterations << " iterations, " << plan.states.size() << " steps\n";
        return EXIT_SUCCESS;
    }
    catch (const std::exception &e)
    {
        std::cerr << "gbt_consumer: " << e.what() << "\n";
        return EXIT_FAILURE;
    }
}
