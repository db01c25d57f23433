// The only translation unit of gbt that includes CGAL (see CMakeLists.txt: it is compiled into
// the internal gbt_cgal library so that CGAL's -frounding-math never reaches the risk code).
#include "gbt/geometry/PolygonPartition.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <iterator>
#include <list>

namespace gbt::geometry
{
std::vector<std::vector<Eigen::Vector2d>> partitionConvexCgal(const std::vector<Eigen::Vector2d> &polygon)
{
    // Partitioning only selects diagonals between input vertices (no new points are
    // constructed), so exact predicates with inexact constructions are exact here.
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Traits = CGAL::Partition_traits_2<Kernel>;
    using Point = Traits::Point_2;
    using Polygon = Traits::Polygon_2;

    Polygon input;
    for (const auto &v : polygon)
        input.push_back(Point(v.x(), v.y()));
    if (input.is_clockwise_oriented())
        input.reverse_orientation();

    std::list<Polygon> parts;
    CGAL::optimal_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(parts));

    std::vector<std::vector<Eigen::Vector2d>> result;
    result.reserve(parts.size());
    for (const auto &part : parts)
    {
        std::vector<Eigen::Vector2d> out;
        for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it)
            out.emplace_back(it->x(), it->y());
        result.push_back(std::move(out));
    }
    return result;
}
} // namespace gbt::geometry
