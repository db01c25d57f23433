#include "common.h"

#include "gbt/geometry/DecompositionCache.h"
#include "gbt/geometry/MeshLoader.h"
#include "gbt/io/Scene.h"
#include "gbt/io/SceneProblem.h"

#include <Eigen/QR>
#include <cmath>
#include <ctime>
#include <filesystem>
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
    static planning::BeliefProblem problem(io::problemDescription(narrowPassageScene()));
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

namespace gbt::bench
{
unsigned dimensionOf(GridShape shape)
{
    return shape == GridShape::Box3D ? 3 : 2;
}

unsigned cellsPerAxis(std::size_t n, unsigned d)
{
    return static_cast<unsigned>(std::ceil(std::pow(static_cast<double>(n), 1.0 / d) - 1e-9));
}

geometry::ObstacleSetPtr gridWorld(GridShape shape, std::size_t n)
{
    const unsigned d = dimensionOf(shape), m = cellsPerAxis(n, d);
    std::mt19937_64 rng(1000 + n);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<geometry::ConvexPolytope> parts;
    for (std::size_t j = 0; j < n; ++j)
    {
        Eigen::VectorXd cell(d);
        std::size_t rest = j;
        for (unsigned k = 0; k < d; ++k, rest /= m)
            cell[k] = kGridCell * static_cast<double>(rest % m);
        if (shape == GridShape::Polygon2D)
        {
            const int sides = 3 + static_cast<int>(u(rng) * 6.0);
            const double r = 1.0 + 2.0 * u(rng), th = 2.0 * M_PI * u(rng);
            const Eigen::Vector2d c =
                cell + Eigen::Vector2d::Constant(r) + (kGridCell - 2.0 * r) * Eigen::Vector2d(u(rng), u(rng));
            std::vector<Eigen::Vector2d> v;
            for (int i = 0; i < sides; ++i)
            {
                const double a = th + 2.0 * M_PI * i / sides;
                v.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
            }
            parts.push_back(geometry::ConvexPolytope::convexPolygon(v));
        }
        else
        {
            Eigen::VectorXd lo(d), hi(d);
            for (unsigned k = 0; k < d; ++k)
            {
                const double side = 2.0 + 4.0 * u(rng);
                lo[k] = cell[k] + (kGridCell - side) * u(rng);
                hi[k] = lo[k] + side;
            }
            parts.push_back(geometry::ConvexPolytope::box(lo, hi));
        }
    }
    return std::make_shared<geometry::ObstacleSet>(std::move(parts), d);
}

std::string corpusMeshPath(const std::string &name)
{
    std::vector<std::string> candidates{sourcePath("meshes/" + name + ".obj")};
#ifdef GBT_CORPUS_DIR
    candidates.push_back(std::string(GBT_CORPUS_DIR) + "/" + name + ".obj");
#endif
    for (const auto &c : candidates)
        if (std::ifstream(c).good())
            return c;
    return "";
}
} // namespace gbt::bench

namespace gbt::bench
{
std::vector<geometry::ConvexPolytope> corpusParts(const std::string &path)
{
    geometry::CacheSettings settings;
    settings.directory = (std::filesystem::temp_directory_path() / "gbt_bench_cache").string();
    return geometry::DecompositionCache(settings).decomposeFile(path, {}, {}, {}).decomposition.parts;
}
} // namespace gbt::bench
