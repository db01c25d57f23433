#include "support/ThinWall.h"

#include "gbt/io/SceneProblem.h"

#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>

namespace gbt::test
{
io::Scene thinWallScene()
{
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    return io::parseScene(R"(
name: thin-wall
workspace: {bounds: [[0, 20], [0, 20]]}
robot: {radius: 0.0}
system: {model: single_integrator, dt: 0.1, process_noise: 0.0001, feedback_gain: 7.0,
         control_bounds: [-40, 40], steps: [1, 5]}
obstacles:
  - {box: {min: [10, 0], max: [10.05, 20]}}
start: {mean: [8, 10], covariance: 0.01}
goal: {box: {min: [15, 8], max: [17, 12]}}
chance: {p_safe: 0.95, checker: sum_of_bounds}
planner: {name: sst, metric: wasserstein, time: 1, seed: 1, lambda_max: 1, lambda_low: 0.01}
)");
}

ProblemFixture::ProblemFixture(const io::Scene &scene) : problem(io::problemDescription(scene))
{
    const auto &si = problem.spaceInformation();
    control = si->allocControl();
    start = si->allocState();
    si->copyState(start, problem.problemDefinition()->getStartState(0));
}

ProblemFixture::~ProblemFixture()
{
    problem.spaceInformation()->freeControl(control);
    problem.spaceInformation()->freeState(start);
}

void ProblemFixture::setControl(double ux, double uy)
{
    double *u = control->as<ompl::control::RealVectorControlSpace::ControlType>()->values;
    u[0] = ux;
    u[1] = uy;
}
} // namespace gbt::test
