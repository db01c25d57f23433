#include "gbt/geometry/PolygonPartition.h"

#include "gbt/geometry/Region.h"

#include <stdexcept>

namespace gbt::geometry
{
// Defined in cgal/PolygonPartition.cpp (the internal CGAL library).
std::vector<std::vector<Eigen::Vector2d>> partitionConvexCgal(const std::vector<Eigen::Vector2d> &polygon);

std::vector<std::vector<Eigen::Vector2d>> partitionConvex(const std::vector<Eigen::Vector2d> &polygon)
{
    if (!isSimplePolygon(polygon))
        throw std::invalid_argument("polygon is not simple (self-intersecting, repeated vertex or zero area)");
    return partitionConvexCgal(polygon);
}
} // namespace gbt::geometry
