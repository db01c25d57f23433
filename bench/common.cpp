#include "common.h"

#include "gbt/io/Scene.h"

#include <Eigen/QR>
#include <ctime>
#include <fstream>
#include <malloc.h>
#include <unistd.h>

namespace gbt::bench
{
Eigen::MatrixXd randomSpd(std::mt19937_64 &rng, unsigned n, double lo, double hi)
{
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> eig(lo, hi);
    Eigen::MatrixXd M(n, n);
    for (unsigned j = 0; j < n; ++j)
        for (unsigned i = 0; i < n; ++i)
            M(i, j) = normal(rng);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    const Eigen::MatrixXd O = qr.householderQ();
    Eigen::VectorXd lambda(n);
    for (unsigned i = 0; i < n; ++i)
        lambda[i] = eig(rng);
    Eigen::MatrixXd P = O * lambda.asDiagonal() * O.transpose();
    return 0.5 * (P + P.transpose());
}

Eigen::VectorXd randomInBox(std::mt19937_64 &rng, const Eigen::VectorXd &lo, const Eigen::VectorXd &hi)
{
    Eigen::VectorXd x(lo.size());
    for (Eigen::Index i = 0; i < lo.size(); ++i)
        x[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    return x;
}

std::string sourcePath(const std::string &relative)
{
    return std::string(GBT_SOURCE_DIR) + "/" + relative;
}

const io::Scene &narrowPassageScene()
{
    static const io::Scene scene = io::loadScene(sourcePath("examples/scenes/env2_narrow_passage.yaml"));
    return scene;
}

planning::BeliefProblem &narrowPassageProblem()
{
    static planning::BeliefProblem problem(narrowPassageScene());
    return problem;
}

std::size_t residentBytes()
{
    std::ifstream statm("/proc/self/statm");
    std::size_t size = 0, resident = 0;
    statm >> size >> resident;
    return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::size_t heapBytesInUse()
{
    const struct mallinfo2 info = mallinfo2();
    return info.uordblks + info.hblkhd;
}

double threadCpuSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void trimHeap()
{
    malloc_trim(0);
}
} // namespace gbt::bench
