/// \file BeliefNeighborsTest.cpp
/// \brief Tests of belief::BeliefNeighbors: the metric keys bound the distance from below, and
/// every query (nearest within a radius, nearest, best within a radius) equals a linear scan,
/// after insertions and removals, for W2 and Euclidean metrics in 2, 3 and 6 dimensions, with
/// means outside the bounds too.
#include "gbt/belief/BeliefNeighbors.h"

#include <gtest/gtest.h>

#include "support/Random.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{
namespace ob = ompl::base;
using gbt::belief::BeliefNeighbors;
using gbt::belief::BeliefStateSpace;
using gbt::belief::makeMetric;
using StateType = BeliefStateSpace::StateType;

struct Node
{
    ob::State *state{nullptr};
    double cost{0.0};
    BeliefNeighbors<Node *>::Handle handle{0};
    bool in{false};
};

/// \brief A space of n-dimensional beliefs, workspace d, mean bounds [0, 20] on every axis.
std::shared_ptr<BeliefStateSpace> makeSpace(unsigned n, unsigned d, const std::string &metric)
{
    auto space = std::make_shared<BeliefStateSpace>(n, d, makeMetric(metric));
    ob::RealVectorBounds bounds(n);
    bounds.setLow(0.0);
    bounds.setHigh(20.0);
    space->setBounds(bounds);
    return space;
}

/// \brief A random belief: mean in [-2, 22]^n (partly outside the bounds), Sigma and Lambda SPD
/// with eigenvalues log-uniform over six decades, Lambda sometimes zero.
void randomBelief(std::mt19937 &gen, unsigned n, ob::State *s)
{
    auto *b = s->as<StateType>();
    Eigen::Map<Eigen::VectorXd>(b->mean(), n) = gbt::test::randomVector(gen, n, -2.0, 22.0);
    b->setSigma(n, gbt::test::randomSpd(gen, n, 1e-3, 1e3));
    if (std::uniform_int_distribution<int>(0, 3)(gen) == 0)
        b->setLambda(n, Eigen::MatrixXd::Zero(n, n));
    else
        b->setLambda(n, gbt::test::randomSpd(gen, n, 1e-3, 10.0));
}

struct Case
{
    unsigned n, d;
    const char *metric;
};
const Case kCases[] = {{2, 2, "wasserstein"}, {3, 3, "wasserstein"}, {6, 3, "wasserstein"}, {4, 2, "wasserstein"},
                       {3, 1, "wasserstein"}, {6, 2, "wasserstein"}, {3, 3, "euclidean"},   {6, 3, "euclidean"}};

TEST(BeliefNeighborsTest, KeyDistanceBoundsTheMetricFromBelow)
{
    std::mt19937 gen(5);
    for (const Case &c : kCases)
    {
        auto space = makeSpace(c.n, c.d, c.metric);
        ob::State *a = space->allocState(), *b = space->allocState();
        const unsigned kd = space->keyDim();
        ASSERT_EQ(kd, std::string(c.metric) == "wasserstein" ? c.n + 1 : c.n);
        std::vector<double> ka(kd), kb(kd);
        for (int trial = 0; trial < 2000; ++trial)
        {
            randomBelief(gen, c.n, a);
            // Near pairs too, where the bound is tightest.
            if (trial % 2 == 0)
                randomBelief(gen, c.n, b);
            else
            {
                space->copyState(b, a);
                b->as<StateType>()->mean()[0] += 0.01;
                b->as<StateType>()->sigmaPacked(c.n)[gbt::belief::packedSymmetricIndex(0, 0)] *= 1.5;
            }
            space->key(a, ka.data());
            space->key(b, kb.data());
            double k2 = 0.0;
            for (unsigned i = 0; i < kd; ++i)
                k2 += (ka[i] - kb[i]) * (ka[i] - kb[i]);
            for (unsigned i = 0; i < c.n; ++i)
                EXPECT_EQ(ka[i], a->as<StateType>()->mean()[i]);
            const double d = space->distance(a, b);
            // Round-off of W2^2 is a few ulps of |dmu|^2 + tr P1 + tr P2.
            double scale = k2;
            for (double v : ka)
                scale += v * v;
            for (double v : kb)
                scale += v * v;
            EXPECT_LE(k2, d * d + 1e-12 * scale) << c.n << " " << c.metric << " trial " << trial;
        }
        space->freeState(a);
        space->freeState(b);
    }
}

/// \brief What a linear scan over the nodes that are in finds for query \a q and radius \a r:
/// the nearest within r, the nearest, and the cheapest within r (nullptr if none).
struct LinearScan
{
    Node *nearestIn{nullptr}, *nearestAll{nullptr}, *cheapest{nullptr};
    double dIn{0.0}, dAll{std::numeric_limits<double>::infinity()};

    LinearScan(const BeliefStateSpace &space, std::vector<Node> &nodes, const ob::State *q, double r) : dIn(r)
    {
        for (Node &v : nodes)
        {
            if (!v.in)
                continue;
            const double d = space.distance(q, v.state);
            if (d <= dIn)
            {
                dIn = d;
                nearestIn = &v;
            }
            if (d < dAll)
            {
                dAll = d;
                nearestAll = &v;
            }
            if (d <= r && (cheapest == nullptr || v.cost < cheapest->cost))
                cheapest = &v;
        }
    }
};

TEST(BeliefNeighborsTest, QueriesEqualALinearScan)
{
    std::mt19937 gen(6);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const Case &c : kCases)
        for (double cell : {0.5, 3.0, 50.0})
        {
            auto space = makeSpace(c.n, c.d, c.metric);
            BeliefNeighbors<Node *> index(space.get(), cell);
            std::vector<Node> nodes(400);
            for (Node &v : nodes)
            {
                v.state = space->allocState();
                randomBelief(gen, c.n, v.state);
                v.cost = unit(gen);
                v.handle = index.add(&v, v.state);
                v.in = true;
            }
            // Remove a third, re-add some: handles are reused.
            for (std::size_t i = 0; i < nodes.size(); i += 3)
            {
                index.remove(nodes[i].handle);
                nodes[i].in = false;
            }
            for (std::size_t i = 0; i < nodes.size(); i += 9)
            {
                nodes[i].handle = index.add(&nodes[i], nodes[i].state);
                nodes[i].in = true;
            }
            const std::size_t in = std::count_if(nodes.begin(), nodes.end(), [](const Node &v) { return v.in; });
            ASSERT_EQ(index.size(), in);
            std::vector<Node *> listed;
            index.list(listed);
            ASSERT_EQ(listed.size(), in);

            ob::State *q = space->allocState();
            for (int trial = 0; trial < 200; ++trial)
            {
                randomBelief(gen, c.n, q);
                const double r = std::pow(10.0, -1.0 + 2.5 * unit(gen));
                const LinearScan scan(*space, nodes, q, r);
                Node *const nearestIn = scan.nearestIn, *const cheapest = scan.cheapest;
                const double dIn = scan.dIn, dAll = scan.dAll;
                const std::string where = std::to_string(c.n) + c.metric + " cell " + std::to_string(cell) + " trial " +
                                          std::to_string(trial);
                Node *got = nullptr;
                double dist = 0.0;
                EXPECT_EQ(index.nearestWithin(q, r, got, dist), nearestIn != nullptr) << where;
                if (nearestIn != nullptr)
                {
                    EXPECT_EQ(space->distance(q, got->state), dIn) << where;
                    EXPECT_EQ(dist, dIn) << where;
                }
                got = nullptr;
                ASSERT_TRUE(index.nearest(q, got)) << where;
                EXPECT_EQ(space->distance(q, got->state), dAll) << where;
                got = nullptr;
                EXPECT_EQ(index.bestWithin(
                              q, r, [](const Node *a, const Node *b) { return a->cost < b->cost; }, got),
                          cheapest != nullptr)
                    << where;
                if (cheapest != nullptr)
                    EXPECT_EQ(got, cheapest) << where;
            }
            space->freeState(q);
            for (Node &v : nodes)
                space->freeState(v.state);
            // W2 with n >= 3 skips candidates by the space's lower bounds; the answers above are exact.
            if (std::string(c.metric) == "wasserstein" && c.n >= 3)
                EXPECT_GT(index.boundRejections(), 0u) << c.n << " cell " << cell;
            else
                EXPECT_EQ(index.boundRejections(), 0u) << c.n << " cell " << cell;
        }
}

/// \brief W2 that records which beliefs it is evaluated on (by the address of the second mean).
class RecordingMetric : public gbt::belief::BeliefMetric
{
public:
    std::string name() const override { return "recording"; }
    double distance(const double *mu1, const double *P1, const double *mu2, const double *P2, unsigned n) const override
    {
        seen.push_back(mu2);
        return w2_.distance(mu1, P1, mu2, P2, n);
    }
    unsigned keyDim(unsigned n) const override { return w2_.keyDim(n); }
    void key(const double *mu, const double *P, unsigned n, double *k) const override { w2_.key(mu, P, n, k); }
    mutable std::vector<const double *> seen;

private:
    gbt::belief::WassersteinMetric w2_;
};

TEST(BeliefNeighborsTest, NearestEvaluatesNoItemTwice)
{
    // Sample-like queries with large covariances far from a tree of small ones: the keys bound
    // loosely, so the search widens its radius several times. Each item is evaluated at most once
    // per query (the doubling search used to re-evaluate the candidates of its earlier rounds).
    std::mt19937 gen(7);
    for (unsigned n : {3u, 6u})
    {
        auto metric = std::make_shared<RecordingMetric>();
        auto space = std::make_shared<BeliefStateSpace>(n, 3, metric);
        ob::RealVectorBounds bounds(n);
        bounds.setLow(0.0);
        bounds.setHigh(20.0);
        space->setBounds(bounds);
        BeliefNeighbors<Node *> index(space.get(), 1.0);
        std::vector<Node> nodes(300);
        for (Node &v : nodes)
        {
            v.state = space->allocState();
            auto *b = v.state->as<StateType>();
            Eigen::Map<Eigen::VectorXd>(b->mean(), n) = gbt::test::randomVector(gen, n, 0.0, 20.0);
            b->setSigma(n, gbt::test::randomSpd(gen, n, 1e-3, 1.0));
            b->setLambda(n, Eigen::MatrixXd::Zero(n, n));
            v.handle = index.add(&v, v.state);
        }
        ob::State *q = space->allocState();
        std::size_t evaluations = 0;
        for (int trial = 0; trial < 50; ++trial)
        {
            auto *b = q->as<StateType>();
            Eigen::Map<Eigen::VectorXd>(b->mean(), n) = gbt::test::randomVector(gen, n, 0.0, 20.0);
            b->setSigma(n, gbt::test::randomSpd(gen, n, 1.0, 100.0));
            b->setLambda(n, Eigen::MatrixXd::Zero(n, n));
            metric->seen.clear();
            Node *got = nullptr;
            ASSERT_TRUE(index.nearest(q, got));
            std::vector<const double *> seen = metric->seen;
            evaluations += seen.size();
            std::sort(seen.begin(), seen.end());
            EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << n << " trial " << trial;
        }
        EXPECT_GE(evaluations, 50u);
        space->freeState(q);
        for (Node &v : nodes)
            space->freeState(v.state);
    }
}

/// \brief A space like the planner scenes': workspace [0, 100]^2 x [0, 30] (2D: the first two
/// axes), then velocities in [-5, 5].
std::shared_ptr<BeliefStateSpace> makeSceneSpace(unsigned n)
{
    const unsigned d = std::min(n, 3u);
    auto space = std::make_shared<BeliefStateSpace>(n, d, makeMetric("wasserstein"));
    ob::RealVectorBounds bounds(n);
    for (unsigned i = 0; i < n; ++i)
    {
        bounds.low[i] = i < d ? 0.0 : -5.0;
        bounds.high[i] = i < d ? (i < 2 ? 100.0 : 30.0) : 5.0;
    }
    space->setBounds(bounds);
    return space;
}

/// \brief A belief with mean uniform in \a space's bounds and Sigma with eigenvalues log-uniform
/// in [lo, hi] (Lambda zero), or zero covariance if hi = 0 (a point belief).
void sceneBelief(std::mt19937 &gen, const BeliefStateSpace &space, double lo, double hi, ob::State *s)
{
    const unsigned n = space.stateDim();
    auto *b = s->as<StateType>();
    for (unsigned i = 0; i < n; ++i)
        b->mean()[i] = std::uniform_real_distribution<double>(space.getBounds().low[i], space.getBounds().high[i])(gen);
    b->setLambda(n, Eigen::MatrixXd::Zero(n, n));
    if (hi > 0.0)
        b->setSigma(n, gbt::test::randomSpd(gen, n, lo, hi));
    else
        b->setSigma(n, Eigen::MatrixXd::Zero(n, n));
}

TEST(BeliefNeighborsTest, PlannerLikeQueriesEqualALinearScan)
{
    // As in belief-SST: a tree of small covariances (larger where there is no fix: z < 5) and
    // samples with large randomly rotated covariances, small ones and point beliefs; many
    // removals (the cells' and the index's key boxes shrink) and re-insertions. Every answer
    // equals a linear scan, and the large samples' nearest searches read only a part of the
    // keys: the boxes of sqrt(tr P) prune whole cells.
    std::mt19937 gen(12);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (unsigned n : {2u, 3u, 6u})
    {
        auto space = makeSceneSpace(n);
        BeliefNeighbors<Node *> index(space.get(), 5.0), witnesses(space.get(), 1.0);
        std::vector<Node> nodes(700);
        for (Node &v : nodes)
        {
            v.state = space->allocState();
            sceneBelief(gen, *space, 0.01, 0.3, v.state);
            if (n > 2 && v.state->as<StateType>()->mean()[2] < 5.0)
                v.state->as<StateType>()->setLambda(n, gbt::test::randomSpd(gen, n, 0.5, 20.0));
            v.cost = unit(gen);
            v.handle = index.add(&v, v.state);
            witnesses.add(&v, v.state);
            v.in = true;
        }
        for (Node &v : nodes)
            if (unit(gen) < 0.6)
            {
                index.remove(v.handle);
                v.in = false;
            }
        for (Node &v : nodes)
            if (!v.in && unit(gen) < 0.2)
            {
                v.handle = index.add(&v, v.state);
                v.in = true;
            }
        const std::size_t in = std::count_if(nodes.begin(), nodes.end(), [](const Node &v) { return v.in; });
        ASSERT_EQ(index.size(), in);
        ob::State *q = space->allocState();
        unsigned long long largeScanned = 0, largeQueries = 0;
        for (int trial = 0; trial < 90; ++trial)
        {
            const int kind = trial % 3; // large sample, small sample, point belief
            sceneBelief(gen, *space, kind == 0 ? 1.0 : 0.1, kind == 0 ? 100.0 : (kind == 1 ? 0.1 : 0.0), q);
            const LinearScan scan(*space, nodes, q, 5.0);
            Node *const nearestIn = scan.nearestIn, *const cheapest = scan.cheapest;
            const double dIn = scan.dIn, dAll = scan.dAll;
            // The witness index holds every node.
            Node *witness = nullptr;
            double dWitness = 1.0;
            for (Node &v : nodes)
            {
                const double d = space->distance(q, v.state);
                if (d <= dWitness)
                {
                    dWitness = d;
                    witness = &v;
                }
            }
            const std::string where = std::to_string(n) + "D trial " + std::to_string(trial);
            Node *got = nullptr;
            double dist = 0.0;
            EXPECT_EQ(index.nearestWithin(q, 5.0, got, dist), nearestIn != nullptr) << where;
            if (nearestIn != nullptr)
            {
                EXPECT_EQ(dist, dIn) << where;
            }
            got = nullptr;
            EXPECT_EQ(witnesses.nearestWithin(q, 1.0, got, dist), witness != nullptr) << where;
            if (witness != nullptr)
            {
                EXPECT_EQ(dist, dWitness) << where;
            }
            got = nullptr;
            EXPECT_EQ(index.bestWithin(
                          q, 5.0, [](const Node *a, const Node *b) { return a->cost < b->cost; }, got),
                      cheapest != nullptr)
                << where;
            if (cheapest != nullptr)
            {
                EXPECT_EQ(got, cheapest) << where;
            }
            got = nullptr;
            const unsigned long long scanned0 = index.keysScanned();
            ASSERT_TRUE(index.nearest(q, got)) << where;
            EXPECT_EQ(space->distance(q, got->state), dAll) << where;
            if (kind == 0)
            {
                largeScanned += index.keysScanned() - scanned0;
                ++largeQueries;
            }
        }
        // A linear scan reads every key; the planner's old index read nearly all of them here.
        EXPECT_LT(static_cast<double>(largeScanned) / static_cast<double>(largeQueries), 0.25 * static_cast<double>(in))
            << n << "D";
        space->freeState(q);
        for (Node &v : nodes)
            space->freeState(v.state);
    }
}

TEST(BeliefNeighborsTest, RemovingTheOutermostKeysShrinksTheBoxesExactly)
{
    // Items removed in decreasing sqrt(tr P), one by one: each removal takes the key that spans a
    // box; every later query still equals a linear scan.
    std::mt19937 gen(13);
    auto space = makeSceneSpace(6);
    BeliefNeighbors<Node *> index(space.get(), 5.0);
    std::vector<Node> nodes(120);
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        Node &v = nodes[i];
        v.state = space->allocState();
        sceneBelief(gen, *space, 0.01, 0.1 + static_cast<double>(i), v.state);
        v.handle = index.add(&v, v.state);
        v.in = true;
    }
    ob::State *q = space->allocState();
    for (std::size_t i = nodes.size(); i-- > 1;)
    {
        index.remove(nodes[i].handle);
        nodes[i].in = false;
        sceneBelief(gen, *space, 0.01, i % 2 == 0 ? 0.1 : 50.0, q);
        double dAll = std::numeric_limits<double>::infinity();
        for (const Node &v : nodes)
            if (v.in)
                dAll = std::min(dAll, space->distance(q, v.state));
        Node *got = nullptr;
        ASSERT_TRUE(index.nearest(q, got)) << i;
        EXPECT_EQ(space->distance(q, got->state), dAll) << i;
    }
    space->freeState(q);
    for (Node &v : nodes)
        space->freeState(v.state);
}

TEST(BeliefNeighborsTest, EmptyIndexAndBadCellSize)
{
    auto space = makeSpace(2, 2, "wasserstein");
    BeliefNeighbors<Node *> index(space.get(), 1.0);
    ob::State *q = space->allocState();
    Node *got = nullptr;
    double dist = 0.0;
    EXPECT_FALSE(index.nearest(q, got));
    EXPECT_FALSE(index.nearestWithin(q, 1.0, got, dist));
    EXPECT_EQ(index.size(), 0u);
    space->freeState(q);
    EXPECT_THROW(BeliefNeighbors<Node *>(space.get(), 0.0), std::invalid_argument);
}

TEST(BeliefNeighborsTest, QueryWithNaNFindsNothingAndReturns)
{
    // A query whose distances do not compare: nearest() ends after the whole grid and reports no
    // item (it used to report one without setting it, and the one-scan search looped forever).
    std::mt19937 gen(11);
    for (const Case &c : kCases)
    {
        auto space = makeSpace(c.n, c.d, c.metric);
        BeliefNeighbors<Node *> index(space.get(), 1.0);
        std::vector<Node> nodes(50);
        for (Node &v : nodes)
        {
            v.state = space->allocState();
            randomBelief(gen, c.n, v.state);
            v.handle = index.add(&v, v.state);
        }
        ob::State *q = space->allocState();
        randomBelief(gen, c.n, q);
        q->as<StateType>()->mean()[0] = std::numeric_limits<double>::quiet_NaN();
        Node *got = nullptr;
        double dist = 0.0;
        EXPECT_FALSE(index.nearest(q, got)) << c.n << " " << c.metric;
        EXPECT_EQ(got, nullptr);
        EXPECT_FALSE(index.nearestWithin(q, 5.0, got, dist)) << c.n << " " << c.metric;
        space->freeState(q);
        for (Node &v : nodes)
            space->freeState(v.state);
    }
}
} // namespace
