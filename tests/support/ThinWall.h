/// \file ThinWall.h
/// \brief The thin-wall problem shared by the thin-wall and edge-propagation tests.
#pragma once

#include "gbt/io/Scene.h"
#include "gbt/planning/BeliefProblem.h"

namespace gbt::test
{
/// \brief A 20 x 20 m world split by the wall x in [10, 10.05]; the start (8, 10) is 2 m before it,
/// the goal behind it; one step at the largest control (40 m/s, dt 0.1 s) moves 4 m.
io::Scene thinWallScene();

/// \brief The planning problem of a scene with a control and a copy of its start belief.
struct ProblemFixture
{
    /// \brief The problem.
    planning::BeliefProblem problem;
    /// \brief A control of the problem's control space.
    ompl::control::Control *control;
    /// \brief The start belief.
    ompl::base::State *start;
    /// \brief The problem of \a scene (io::problemDescription()).
    explicit ProblemFixture(const io::Scene &scene);
    ~ProblemFixture();
    ProblemFixture(const ProblemFixture &) = delete;
    ProblemFixture &operator=(const ProblemFixture &) = delete;
    /// \brief Sets the control to (ux, uy).
    void setControl(double ux, double uy);
};
} // namespace gbt::test
