// The paper's Fig. 5 (online re-planning), with gbt's Replanner: plan knowing one obstacle, execute
// part of the plan, learn the full world, re-plan from the current belief. Reports, over several
// runs (one seed each), the time to the first re-planned solution with the previous tree reused (warm) and from
// scratch (cold), and writes pictures of the last run.
//
//   gbt_replanning_demo [--known SCENE] [--world SCENE] [--runs N] [--seed S] [--initial SECONDS]
//                       [--budget SECONDS] [--executed STEPS] [--svg-dir DIR]
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"
#include "gbt/io/Svg.h"
#include "gbt/planning/Replanner.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <vector>

#ifndef GBT_SOURCE_DIR
#define GBT_SOURCE_DIR "."
#endif

namespace
{
double median(std::vector<double> v)
{
    if (v.empty())
        return -1.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
} // namespace

int main(int argc, char **argv)
{
    std::string known = std::string(GBT_SOURCE_DIR) + "/examples/scenes/fig5_known.yaml";
    std::string world = std::string(GBT_SOURCE_DIR) + "/examples/scenes/fig5_world.yaml";
    unsigned runs = 20;
    std::uint32_t seed = 1;
    double initial = 1.0;
    double budget = 2.0;
    unsigned executed = 10;
    std::string svgDir;
    CLI::App app{"Online re-planning (the paper's Fig. 5): warm vs cold re-plan times"};
    app.add_option("--known", known, "Scene with the world known at first");
    app.add_option("--world", world, "Scene with the world learnt during execution (its obstacles and regions)");
    app.add_option("--runs", runs, "Runs (each: initial plan, update, warm and cold re-plan)");
    app.add_option("--seed", seed, "Seed of the first run; run r uses seed + r");
    app.add_option("--initial", initial, "Initial planning time (s); the paper's Fig. 5 used 1 s");
    app.add_option("--budget", budget, "Re-planning time limit (s)");
    app.add_option("--executed", executed, "Steps of the initial plan executed before the update");
    app.add_option("--svg-dir", svgDir, "Write initial.svg and replanned.svg of the last run here");
    CLI11_PARSE(app, argc, argv);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    try
    {
        const gbt::io::Scene knownScene = gbt::io::loadScene(known);
        const gbt::io::Scene worldScene = gbt::io::loadScene(world);
        std::vector<double> warm, cold;
        unsigned warmSolved = 0, coldSolved = 0, warmIn05 = 0, coldIn05 = 0, visited = 0;
        std::printf("run  initial_cost  kept  dropped  reuse_s  warm_first_s  warm_cost  cold_first_s  cold_cost\n");
        for (unsigned r = 0; r < runs; ++r)
        {
            // OMPL logs an error when the seed changes after random numbers were drawn, but the
            // new seed takes effect for the generators created afterwards (this run's planners).
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
            ompl::RNG::setSeed(seed + r);
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            gbt::planning::Replanner replanner(gbt::io::problemDescription(knownScene));
            const gbt::planning::Plan first = replanner.plan(initial);
            if (!first.exact)
            {
                std::printf("%3u  no initial plan in %.1f s\n", r, initial);
                continue;
            }
            const auto current = replanner.plannedBelief(executed);

            // Cold: a fresh problem in the full world from the same belief.
            gbt::planning::BeliefProblem coldProblem(gbt::io::problemDescription(worldScene));
            coldProblem.setStartBelief(current.get());
            const gbt::planning::Plan coldPlan = coldProblem.solve(budget);

            // Warm: the same re-planner, world updated, previous tree reused.
            replanner.setWorld(gbt::io::sceneObstacleSets(worldScene), worldScene.measurementRegions);
            const gbt::planning::ReplanResult w = replanner.replan(executed, budget, true);

            const bool wOk = w.plan.exact, cOk = coldPlan.exact;
            warmSolved += wOk;
            coldSolved += cOk;
            const double wt = wOk ? w.timeToFirstSolution : budget;
            const double ct = cOk ? coldPlan.timeToFirstSolution : budget;
            warm.push_back(wOk ? wt : 1e9);
            cold.push_back(cOk ? ct : 1e9);
            warmIn05 += wOk && wt <= 0.5;
            coldIn05 += cOk && ct <= 0.5;
            bool inRegion = false;
            for (const auto &s : w.plan.states)
                for (const auto &region : worldScene.measurementRegions)
                    inRegion = inRegion || region.region.contains(s.mean.data());
            visited += wOk && inRegion;
            std::printf("%3u  %12.2f  %4zu  %7zu  %7.4f  %12.4f  %9.2f  %12.4f  %9.2f\n", r, first.cost, w.keptNodes,
                        w.droppedNodes, w.reuseSeconds, wOk ? wt : -1.0, wOk ? w.plan.cost : -1.0, cOk ? ct : -1.0,
                        cOk ? coldPlan.cost : -1.0);
            if (r + 1 == runs && !svgDir.empty())
            {
                gbt::io::writeSvg(knownScene, &first, svgDir + "/initial.svg");
                gbt::io::writeSvg(worldScene, &w.plan, svgDir + "/replanned.svg");
            }
        }
        std::printf("\nwarm: solved %u/%u, median time to first solution %.4f s, within 0.5 s: %u\n", warmSolved, runs,
                    median(warm), warmIn05);
        std::printf("cold: solved %u/%u, median time to first solution %.4f s, within 0.5 s: %u\n", coldSolved, runs,
                    median(cold), coldIn05);
        std::printf("warm re-plans that pass through a measurement region: %u/%u\n", visited, warmSolved);
        std::printf("(unsolved runs count as infinitely slow in the medians; budget %.2f s, %u steps executed)\n",
                    budget, executed);
    }
    catch (const std::exception &e)
    {
        std::cerr << "gbt_replanning_demo: error: " << e.what() << '\n';
        return 2;
    }
    return 0;
}
