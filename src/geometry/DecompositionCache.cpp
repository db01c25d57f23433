#include "gbt/geometry/DecompositionCache.h"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ompl/util/Console.h>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unistd.h>

namespace gbt::geometry
{
namespace
{
namespace fs = std::filesystem;

/// Bump whenever the file layout or the meaning of a decomposition changes.
constexpr std::uint32_t kFormatVersion = 3;
constexpr char kMagic[8] = {'G', 'B', 'T', 'D', 'C', 'A', 'C', 'H'};

/// Two independent 64-bit hashes (FNV-1a and a multiply-rotate mix) over the
/// same bytes.
class Hasher
{
public:
    void bytes(const void *data, std::size_t n)
    {
        const auto *p = static_cast<const unsigned char *>(data);
        for (std::size_t i = 0; i < n; ++i)
        {
            a_ = (a_ ^ p[i]) * 0x100000001b3ULL;
            b_ = ((b_ + p[i]) * 0x9e3779b97f4a7c15ULL);
            b_ ^= b_ >> 29;
        }
    }
    template <class T> void value(const T &v) { bytes(&v, sizeof(T)); }
    std::string hex() const
    {
        std::ostringstream s;
        s << std::hex << std::setfill('0') << std::setw(16) << a_ << std::setw(16) << b_;
        return s.str();
    }
    std::uint64_t first() const { return a_; }

private:
    std::uint64_t a_{0xcbf29ce484222325ULL}, b_{0x84222325cbf29ce4ULL};
};

/// Binary writer into a string.
struct Writer
{
    std::string buf;
    template <class T> void value(const T &v) { buf.append(reinterpret_cast<const char *>(&v), sizeof(T)); }
    void doubles(const double *p, std::size_t n) { buf.append(reinterpret_cast<const char *>(p), n * sizeof(double)); }
    void text(const std::string &s)
    {
        value(static_cast<std::uint64_t>(s.size()));
        buf.append(s);
    }
    void parts(const std::vector<ConvexPolytope> &parts)
    {
        value(static_cast<std::uint64_t>(parts.size()));
        for (const auto &p : parts)
        {
            value(static_cast<std::uint32_t>(p.dimension()));
            value(static_cast<std::uint32_t>(p.numFaces()));
            for (unsigned i = 0; i < p.numFaces(); ++i)
                for (unsigned j = 0; j < p.dimension(); ++j)
                    value(p.normals()(i, j));
            doubles(p.offsets().data(), p.numFaces());
            value(static_cast<std::uint32_t>(p.vertices().size()));
            for (const auto &v : p.vertices())
                doubles(v.data(), p.dimension());
        }
    }
};

/// \brief The exact identity of a cached result: every byte it depends on
/// (format version, kind, options, placed mesh). A cache file stores it in full
/// and a load compares it in full, so a file whose name (a 128-bit hash of the
/// fingerprint) collides never yields another mesh's parts. A new option that
/// changes the result must be added with field() in fingerprint() below.
class Fingerprint
{
public:
    explicit Fingerprint(char kind)
    {
        field(kFormatVersion);
        field(kind);
    }
    /// Appends a trivially copyable value (its object bytes).
    template <class T> Fingerprint &field(const T &v)
    {
        static_assert(std::is_trivially_copyable_v<T>, "fingerprint fields are raw bytes");
        w_.value(v);
        return *this;
    }
    /// Appends the placed mesh: vertex positions and triangles, with their
    /// counts.
    Fingerprint &mesh(const TriangleMesh &m)
    {
        field(static_cast<std::uint64_t>(m.vertices.size()));
        for (const auto &v : m.vertices)
            w_.doubles(v.data(), 3);
        field(static_cast<std::uint64_t>(m.triangles.size()));
        for (const auto &t : m.triangles)
            w_.buf.append(reinterpret_cast<const char *>(t.data()), sizeof(t));
        return *this;
    }
    const std::string &bytes() const { return w_.buf; }
    /// The file name stem: a hash of bytes().
    std::string key() const
    {
        Hasher h;
        h.bytes(w_.buf.data(), w_.buf.size());
        return h.hex();
    }

private:
    Writer w_;
};

Fingerprint fingerprint(const TriangleMesh &mesh, const DecompositionOptions &o)
{
    Fingerprint f('3');
    f.field(static_cast<int>(o.fallback)).field(o.minThickness);
    f.field(static_cast<std::uint64_t>(o.maxExactFaces)).field(o.exactSeconds);
    f.field(static_cast<std::uint64_t>(o.coverResolution)).field(o.margin);
    f.mesh(mesh);
    return f;
}

Fingerprint fingerprint(const TriangleMesh &mesh, const FootprintOptions &o)
{
    Fingerprint f('2');
    f.field(o.minThickness);
    f.mesh(mesh);
    return f;
}

/// Bounds-checked binary reader; throws std::runtime_error on any overrun or
/// bad value.
struct Reader
{
    const std::string &buf;
    std::size_t pos{0};
    template <class T> T value()
    {
        T v;
        need(sizeof(T));
        std::memcpy(&v, buf.data() + pos, sizeof(T));
        pos += sizeof(T);
        return v;
    }
    void need(std::size_t n) const
    {
        if (n > buf.size() - pos)
            throw std::runtime_error("truncated");
    }
    std::size_t count(std::size_t itemBytes)
    {
        const auto n = value<std::uint64_t>();
        if (itemBytes > 0 && n > (buf.size() - pos) / itemBytes)
            throw std::runtime_error("bad count");
        return static_cast<std::size_t>(n);
    }
    std::string text()
    {
        const std::size_t n = count(1);
        std::string s = buf.substr(pos, n);
        pos += n;
        return s;
    }
    std::vector<ConvexPolytope> parts()
    {
        std::vector<ConvexPolytope> out(count(8));
        for (auto &p : out)
        {
            const auto d = value<std::uint32_t>(), f = value<std::uint32_t>();
            if ((d != 2 && d != 3) || f == 0 || f > buf.size())
                throw std::runtime_error("bad part");
            Eigen::MatrixXd N(f, d);
            Eigen::VectorXd b(f);
            for (unsigned i = 0; i < f; ++i)
                for (unsigned j = 0; j < d; ++j)
                    N(i, j) = value<double>();
            for (unsigned i = 0; i < f; ++i)
                b[i] = value<double>();
            const auto nv = value<std::uint32_t>();
            need(static_cast<std::size_t>(nv) * d * sizeof(double));
            std::vector<Eigen::VectorXd> v(nv, Eigen::VectorXd(d));
            for (auto &x : v)
                for (unsigned j = 0; j < d; ++j)
                    x[j] = value<double>();
            p = ConvexPolytope(std::move(N), std::move(b),
                               std::move(v)); // validates (finite, non-zero normals)
        }
        return out;
    }
};

std::uint64_t checksum(const std::string &payload)
{
    Hasher h;
    h.bytes(payload.data(), payload.size());
    return h.first();
}

/// The payload of a cache file, or throws std::runtime_error if it is missing
/// or corrupted.
bool readPayload(const std::string &file, const std::string &fingerprint, std::string &payload)
{
    std::ifstream in(file, std::ios::binary);
    if (!in)
        return false;
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Reader r{all};
    r.need(sizeof(kMagic));
    if (std::memcmp(all.data(), kMagic, sizeof(kMagic)) != 0)
        throw std::runtime_error("not a gbt cache file");
    r.pos = sizeof(kMagic);
    if (r.value<std::uint32_t>() != kFormatVersion)
        throw std::runtime_error("other format version");
    if (r.text() != fingerprint)
        throw std::runtime_error("fingerprint mismatch: the file holds another mesh or other options");
    payload = r.text();
    if (r.value<std::uint64_t>() != checksum(payload) || r.pos != all.size())
        throw std::runtime_error("checksum mismatch");
    return true;
}

void writeFile(const std::string &file, const std::string &fingerprint, const std::string &payload)
{
    Writer w;
    w.buf.append(kMagic, sizeof(kMagic));
    w.value(kFormatVersion);
    w.text(fingerprint);
    w.text(payload);
    w.value(checksum(payload));
    // Write next to the target and rename, so that a concurrent reader never sees
    // half a file.
    static std::atomic<unsigned> counter{0};
    const std::string tmp = file + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(w.buf.data(), static_cast<std::streamsize>(w.buf.size()));
        if (!out)
            throw std::runtime_error("cannot write " + tmp);
    }
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec)
    {
        fs::remove(tmp, ec);
        throw std::runtime_error("cannot write " + file);
    }
}

std::string encode(const Decomposition &d)
{
    Writer w;
    w.parts(d.parts);
    w.value(static_cast<std::uint64_t>(d.components.size()));
    for (const auto &c : d.components)
    {
        w.value(static_cast<std::uint64_t>(c.triangles));
        w.value(static_cast<std::uint8_t>(c.closed ? 1 : 0));
        w.text(c.method);
        w.value(static_cast<std::uint64_t>(c.parts));
        w.value(static_cast<std::uint64_t>(c.droppedSlivers));
    }
    w.value(d.seconds);
    return w.buf;
}

Decomposition decode3(const std::string &payload)
{
    Reader r{payload};
    Decomposition d;
    d.parts = r.parts();
    d.components.resize(r.count(8 + 1 + 8 + 8 + 8));
    for (auto &c : d.components)
    {
        c.triangles = r.value<std::uint64_t>();
        c.closed = r.value<std::uint8_t>() != 0;
        c.method = r.text();
        c.parts = r.value<std::uint64_t>();
        c.droppedSlivers = r.value<std::uint64_t>();
    }
    d.seconds = r.value<double>();
    if (r.pos != payload.size())
        throw std::runtime_error("trailing bytes");
    return d;
}

std::string encode(const Footprint &f)
{
    Writer w;
    w.parts(f.parts);
    const FootprintReport &r = f.report;
    for (std::size_t v : {r.triangles, r.edgeOn, r.covered, r.points, r.polygons, r.holes, r.parts})
        w.value(static_cast<std::uint64_t>(v));
    w.value(r.area);
    w.value(r.seconds);
    return w.buf;
}

Footprint decode2(const std::string &payload)
{
    Reader r{payload};
    Footprint f;
    f.parts = r.parts();
    FootprintReport &p = f.report;
    for (std::size_t *v : {&p.triangles, &p.edgeOn, &p.covered, &p.points, &p.polygons, &p.holes, &p.parts})
        *v = r.value<std::uint64_t>();
    p.area = r.value<double>();
    p.seconds = r.value<double>();
    if (r.pos != payload.size() || p.parts != f.parts.size())
        throw std::runtime_error("trailing bytes or part count mismatch");
    return f;
}

/// Loads from the cache or computes and stores; \a decode and \a compute return
/// the same type.
template <class Result, class Decode, class Compute>
Result cached(const std::string &directory, const Fingerprint &id, bool *hit, Decode decode, Compute compute)
{
    if (hit != nullptr)
        *hit = false;
    if (directory.empty())
        return compute();
    const std::string file = (fs::path(directory) / (id.key() + ".gbtdc")).string();
    try
    {
        std::string payload;
        if (readPayload(file, id.bytes(), payload))
        {
            Result r = decode(payload);
            if (hit != nullptr)
                *hit = true;
            return r;
        }
    }
    catch (const std::exception &e)
    {
        OMPL_WARN("gbt: ignoring the cache file %s (%s); recomputing", file.c_str(), e.what());
    }
    Result r = compute();
    try
    {
        writeFile(file, id.bytes(), encode(r));
    }
    catch (const std::exception &e)
    {
        OMPL_WARN("gbt: decomposition cache not written (%s)", e.what());
    }
    return r;
}
} // namespace

std::string defaultCacheDirectory()
{
    if (const char *d = std::getenv("GBT_CACHE_DIR"); d != nullptr && *d != '\0')
        return d;
    if (const char *d = std::getenv("XDG_CACHE_HOME"); d != nullptr && *d != '\0')
        return (fs::path(d) / "gbt").string();
    if (const char *d = std::getenv("HOME"); d != nullptr && *d != '\0')
        return (fs::path(d) / ".cache" / "gbt").string();
    return "";
}

DecompositionCache::DecompositionCache(const CacheSettings &settings)
{
    if (!settings.enabled)
        return;
    const std::string dir = settings.directory.empty() ? defaultCacheDirectory() : settings.directory;
    if (dir.empty())
        return;
    std::error_code ec;
    fs::create_directories(dir, ec);
    // Probe that the directory can be written, once, so that an unusable cache
    // warns only here.
    const fs::path probe = fs::path(dir) / ".gbt_write_probe";
    {
        std::ofstream out(probe, std::ios::trunc);
        out << "gbt";
        if (ec || !out)
        {
            OMPL_WARN("gbt: decomposition cache directory '%s' is not writable; "
                      "continuing without cache",
                      dir.c_str());
            return;
        }
    }
    fs::remove(probe, ec);
    directory_ = dir;
}

std::string DecompositionCache::fileFor(const TriangleMesh &mesh, const DecompositionOptions &options) const
{
    return directory_.empty() ? "" : (fs::path(directory_) / (fingerprint(mesh, options).key() + ".gbtdc")).string();
}

std::string DecompositionCache::fileFor(const TriangleMesh &mesh, const FootprintOptions &options) const
{
    return directory_.empty() ? "" : (fs::path(directory_) / (fingerprint(mesh, options).key() + ".gbtdc")).string();
}

Decomposition DecompositionCache::decompose(const TriangleMesh &mesh, const DecompositionOptions &options, bool *hit)
{
    return cached<Decomposition>(directory_, fingerprint(mesh, options), hit, decode3,
                                 [&] { return decomposeMesh(mesh, options); });
}

Footprint DecompositionCache::footprint(const TriangleMesh &mesh, const FootprintOptions &options, bool *hit)
{
    return cached<Footprint>(directory_, fingerprint(mesh, options), hit, decode2,
                             [&] { return footprintPartition(mesh, options); });
}
} // namespace gbt::geometry
