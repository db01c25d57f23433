#include "support/SyntheticMeshes.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace gbt::test
{
using geometry::TriangleMesh;

namespace
{
/// Adds the quad a, b, c, d (counter-clockwise seen from outside) as two triangles.
void quad(TriangleMesh &m, int a, int b, int c, int d)
{
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
}

int vertex(TriangleMesh &m, const Eigen::Vector3d &p)
{
    m.vertices.push_back(p);
    return static_cast<int>(m.vertices.size()) - 1;
}
} // namespace

TriangleMesh doubleSidedTrap(double side, int n)
{
    TriangleMesh m;
    const double h = side / n;
    // Face k: axis a = k / 2, at 0 (k even) or side (k odd); u, v the other two axes.
    for (int k = 0; k < 6; ++k)
    {
        const int a = k / 2, u = (a + 1) % 3, v = (a + 2) % 3;
        const bool high = k % 2 == 1;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
            {
                if (k == 1 && i == n / 2 && j == n / 2)
                    continue; // the exit
                for (int back = 0; back < 2; ++back)
                {
                    int c[4];
                    const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
                    for (int q = 0; q < 4; ++q)
                    {
                        Eigen::Vector3d p = Eigen::Vector3d::Zero();
                        p[a] = high ? side : 0.0;
                        p[u] = (i + di[q]) * h;
                        p[v] = (j + dj[q]) * h;
                        c[q] = vertex(m, p);
                    }
                    if (high != (back == 1))
                        quad(m, c[0], c[1], c[2], c[3]);
                    else
                        quad(m, c[0], c[3], c[2], c[1]);
                }
            }
    }
    return m;
}

TriangleMesh crackedCube(double jitter, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-jitter, jitter);
    TriangleMesh m;
    auto jittered = [&](Eigen::Vector3d p)
    {
        for (int k = 0; k < 3; ++k)
            p[k] += noise(rng);
        return vertex(m, p);
    };
    using V = Eigen::Vector3d;
    // -y face (y = 0), outward -y, split into four quads.
    {
        int g[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                g[i][j] = jittered(V(0.5 * i, 0.0, 0.5 * j)); // x = 0.5 i, z = 0.5 j
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                quad(m, g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]);
    }
    auto face = [&](V a, V b, V c, V d, bool twice)
    {
        const int p = jittered(a), q = jittered(b), r = jittered(c), s = jittered(d);
        quad(m, p, q, r, s);
        if (twice)
            quad(m, jittered(a), jittered(b), jittered(c), jittered(d));
    };
    face(V(0, 1, 0), V(0, 1, 1), V(1, 1, 1), V(1, 1, 0), false); // +y
    face(V(0, 0, 0), V(0, 0, 1), V(0, 1, 1), V(0, 1, 0), false); // -x
    face(V(1, 0, 0), V(1, 1, 0), V(1, 1, 1), V(1, 0, 1), false); // +x
    face(V(0, 0, 0), V(0, 1, 0), V(1, 1, 0), V(1, 0, 0), false); // -z
    face(V(0, 0, 1), V(1, 0, 1), V(1, 1, 1), V(0, 1, 1), true);  // +z, stored twice
    return m;
}

TriangleMesh twistedStar(int points, int rings, double height, double twist)
{
    TriangleMesh m;
    const int ring = 2 * points;
    for (int r = 0; r < rings; ++r)
    {
        const double z = height * r / (rings - 1), phi = twist * r / (rings - 1);
        for (int k = 0; k < ring; ++k)
        {
            const double rad = k % 2 == 0 ? 1.0 : 0.5, ang = phi + M_PI * k / points;
            vertex(m, Eigen::Vector3d(rad * std::cos(ang), rad * std::sin(ang), z));
        }
    }
    for (int r = 0; r + 1 < rings; ++r)
        for (int k = 0; k < ring; ++k)
        {
            const int a = r * ring + k, b = r * ring + (k + 1) % ring;
            quad(m, a, b, b + ring, a + ring);
        }
    const int bottom = vertex(m, Eigen::Vector3d(0, 0, 0)), top = vertex(m, Eigen::Vector3d(0, 0, height));
    for (int k = 0; k < ring; ++k)
    {
        m.triangles.push_back({bottom, (k + 1) % ring, k});
        const int base = (rings - 1) * ring;
        m.triangles.push_back({top, base + k, base + (k + 1) % ring});
    }
    return m;
}

Eigen::Vector3d pointOnTriangle(const TriangleMesh &mesh, std::size_t t, std::mt19937 &rng)
{
    std::uniform_real_distribution<double> u(0, 1);
    double a = u(rng), b = u(rng);
    if (a + b > 1)
    {
        a = 1 - a;
        b = 1 - b;
    }
    const auto &tri = mesh.triangles[t];
    const Eigen::Vector3d &p0 = mesh.vertices[static_cast<std::size_t>(tri[0])];
    return p0 + a * (mesh.vertices[static_cast<std::size_t>(tri[1])] - p0) +
           b * (mesh.vertices[static_cast<std::size_t>(tri[2])] - p0);
}

bool inSomePart(const std::vector<geometry::ConvexPolytope> &parts, const Eigen::Vector3d &x)
{
    for (const auto &p : parts)
        if (p.contains(x))
            return true;
    return false;
}

std::size_t uncoveredSurfaceSamples(const TriangleMesh &mesh, const std::vector<geometry::ConvexPolytope> &parts,
                                    int perTriangle, unsigned seed)
{
    std::mt19937 rng(seed);
    std::size_t missed = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < perTriangle; ++k)
            missed += inSomePart(parts, pointOnTriangle(mesh, t, rng)) ? 0 : 1;
    return missed;
}

namespace
{
/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b,
                                  const Eigen::Vector3d &c)
{
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return a + d1 / (d1 - d3) * ab;
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return a + d2 / (d2 - d6) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}
} // namespace

double distanceToSurface(const TriangleMesh &mesh, const Eigen::Vector3d &x)
{
    double best = std::numeric_limits<double>::infinity();
    for (const auto &t : mesh.triangles)
        best = std::min(best, (x - closestOnTriangle(x, mesh.vertices[static_cast<std::size_t>(t[0])],
                                                     mesh.vertices[static_cast<std::size_t>(t[1])],
                                                     mesh.vertices[static_cast<std::size_t>(t[2])]))
                                  .norm());
    return best;
}

TriangleMesh displacedOctahedron(const Eigen::Vector3d &centre, double radius, double displacement, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> g;
    // Drawn one at a time: the order of evaluation of a call's arguments is unspecified.
    auto gaussian3 = [&]
    {
        Eigen::Vector3d v;
        for (int k = 0; k < 3; ++k)
            v[k] = g(rng);
        return v;
    };
    const double w = g(rng);
    const Eigen::Vector3d axis = gaussian3();
    const Eigen::Quaterniond turn = Eigen::Quaterniond(w, axis.x(), axis.y(), axis.z()).normalized();
    std::vector<Eigen::Vector3d> corner;
    for (int k = 0; k < 3; ++k)
        for (double s : {1.0, -1.0})
            corner.push_back(centre + turn * (s * radius * Eigen::Vector3d::Unit(k)));
    TriangleMesh m;
    std::vector<char> seen(corner.size(), 0);
    auto copy = [&](int c)
    {
        Eigen::Vector3d p = corner[static_cast<std::size_t>(c)];
        if (seen[static_cast<std::size_t>(c)] != 0)
            p += displacement * gaussian3().normalized();
        seen[static_cast<std::size_t>(c)] = 1;
        return vertex(m, p);
    };
    // Corners 2 k and 2 k + 1 lie on +-axis k; a face takes one of each pair, wound outwards.
    for (int x = 0; x < 2; ++x)
        for (int y = 0; y < 2; ++y)
            for (int z = 0; z < 2; ++z)
            {
                const int a = x, b = 2 + y, c = 4 + z;
                if ((x + y + z) % 2 == 0)
                    m.triangles.push_back({copy(a), copy(b), copy(c)});
                else
                    m.triangles.push_back({copy(a), copy(c), copy(b)});
            }
    return m;
}

void writeObj(const TriangleMesh &mesh, const std::string &path)
{
    std::ofstream out(path);
    out.precision(17);
    for (const auto &v : mesh.vertices)
        out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto &t : mesh.triangles)
        out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}
} // namespace gbt::test
