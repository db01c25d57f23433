#include "gbt/geometry/ObstacleSet.h"

#include "gbt/geometry/CollisionWorld.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gbt::geometry
{
ObstacleSet::ObstacleSet(std::vector<ConvexPolytope> parts, unsigned dimension)
  : parts_(std::move(parts)), d_(dimension)
{
    if (d_ != 2 && d_ != 3)
        throw std::invalid_argument("ObstacleSet: workspace dimension must be 2 or 3");
    faceBegin_.reserve(parts_.size() + 1);
    faceBegin_.push_back(0);
    for (const auto &p : parts_)
    {
        if (p.dimension() != d_)
            throw std::invalid_argument("ObstacleSet: part of the wrong dimension");
        for (unsigned f = 0; f < p.numFaces(); ++f)
        {
            for (unsigned k = 0; k < d_; ++k)
                normals_.push_back(p.normals()(f, k));
            offsets_.push_back(p.offsets()[f]);
        }
        faceBegin_.push_back(offsets_.size());
    }
}

bool ObstacleSet::containsPoint(const double *x) const
{
    for (std::size_t j = 0; j < parts_.size(); ++j)
    {
        bool inside = true;
        for (std::size_t f = faceBegin_[j]; f < faceBegin_[j + 1] && inside; ++f)
        {
            const double *a = normal(f);
            double ax = 0.0;
            for (unsigned k = 0; k < d_; ++k)
                ax += a[k] * x[k];
            inside = ax <= offsets_[f];
        }
        if (inside)
            return true;
    }
    return false;
}

ObstacleSet::ObstacleSet(std::vector<ConvexPolytope> parts, unsigned dimension, std::vector<ClosedMesh> closedMeshes)
  : ObstacleSet(std::move(parts), dimension)
{
    if (!closedMeshes.empty() && d_ != 3)
        throw std::invalid_argument("ObstacleSet: closed meshes need a 3D workspace");
    closedMeshes_ = std::move(closedMeshes);
    covered_.assign(parts_.size(), 0);
    for (const auto &m : closedMeshes_)
        for (std::size_t j : m.parts())
        {
            if (j >= parts_.size())
                throw std::invalid_argument("ObstacleSet: closed mesh names part " + std::to_string(j) + " of only " +
                                            std::to_string(parts_.size()));
            covered_[j] = 1;
        }
}

bool ObstacleSet::insideObstacle(const double *x) const
{
    if (closedMeshes_.empty())
        return containsPoint(x);
    auto inPart = [&](std::size_t j)
    {
        for (std::size_t f = faceBegin_[j]; f < faceBegin_[j + 1]; ++f)
        {
            const double *a = normal(f);
            if (a[0] * x[0] + a[1] * x[1] + a[2] * x[2] > offsets_[f])
                return false;
        }
        return true;
    };
    for (std::size_t j = 0; j < parts_.size(); ++j)
        if (!covered_[j] && inPart(j))
            return true;
    // A closed mesh's inflated parts contain its solid grown by the radius, so the exact (and
    // costlier) test is needed only for points inside one of them.
    for (const auto &m : closedMeshes_)
        if (std::any_of(m.parts().begin(), m.parts().end(), inPart) && m.contains(x))
            return true;
    return false;
}

const CollisionWorld &ObstacleSet::world() const
{
    std::call_once(worldOnce_, [this]() { world_ = std::make_shared<const CollisionWorld>(parts_, d_); });
    return *world_;
}

std::shared_ptr<const CollisionWorld> ObstacleSet::worldPtr() const
{
    world();
    return world_;
}
} // namespace gbt::geometry
