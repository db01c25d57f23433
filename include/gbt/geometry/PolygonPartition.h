/// \file PolygonPartition.h
/// \brief Convex partition of simple polygons (backed by CGAL Partition_2, kept out of this header).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace gbt::geometry
{
/// \brief Partitions a simple polygon (either orientation) into convex polygons whose union is the
/// polygon (CGAL's optimal_convex_partition_2: minimal number of parts). Each returned polygon is
/// counter-clockwise. \throws std::invalid_argument if the polygon is not simple.
std::vector<std::vector<Eigen::Vector2d>> partitionConvex(const std::vector<Eigen::Vector2d> &polygon);
} // namespace gbt::geometry
