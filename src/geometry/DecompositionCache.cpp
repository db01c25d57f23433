#include "gbt/geometry/DecompositionCache.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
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
constexpr std::uint32_t kFormatVersion = 4;
constexpr char kMagic[8] = {'G', 'B', 'T', 'D', 'C', 'A', 'C', 'H'};

/// Two independent 64-bit hashes (a multiply-xor and a multiply-rotate mix) over the same bytes,
/// eight at a time (~1 GB/s: a 10 MB mesh file costs ~10 ms).
class Hasher
{
public:
    void bytes(const void *data, std::size_t n)
    {
        const auto *p = static_cast<const unsigned char *>(data);
        std::size_t i = 0;
        for (; i + 8 <= n; i += 8)
        {
            std::uint64_t w;
            std::memcpy(&w, p + i, 8);
            mix(w);
        }
        std::uint64_t tail = n - i; // the length of the tail, so trailing zeros count
        for (; i < n; ++i)
            tail = (tail << 8) | p[i];
        mix(tail);
    }
    std::string hex() const
    {
        std::ostringstream s;
        s << std::hex << std::setfill('0') << std::setw(16) << a_ << std::setw(16) << b_;
        return s.str();
    }
    std::uint64_t first() const { return a_; }

private:
    void mix(std::uint64_t w)
    {
        a_ = (a_ ^ w) * 0x100000001b3ULL;
        a_ ^= a_ >> 32;
        b_ = (b_ + w) * 0x9e3779b97f4a7c15ULL;
        b_ = (b_ << 31) | (b_ >> 33);
    }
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
    /// Per part: dimension d, faces f, vertices n, then the normals (column-major f x d), the
    /// offsets and the vertices, as doubles.
    void parts(const std::vector<ConvexPolytope> &parts)
    {
        value(static_cast<std::uint64_t>(parts.size()));
        for (const auto &p : parts)
        {
            value(static_cast<std::uint32_t>(p.dimension()));
            value(static_cast<std::uint32_t>(p.numFaces()));
            value(static_cast<std::uint32_t>(p.vertices().size()));
            doubles(p.normals().data(), static_cast<std::size_t>(p.normals().size()));
            doubles(p.offsets().data(), p.numFaces());
            for (const auto &v : p.vertices())
                doubles(v.data(), p.dimension());
        }
    }
    void mesh(const TriangleMesh &m)
    {
        value(static_cast<std::uint64_t>(m.vertices.size()));
        for (const auto &v : m.vertices)
            doubles(v.data(), 3);
        value(static_cast<std::uint64_t>(m.triangles.size()));
        buf.append(reinterpret_cast<const char *>(m.triangles.data()), m.triangles.size() * sizeof(m.triangles[0]));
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
        w_.mesh(m);
        return *this;
    }
    /// Appends a string with its length (e.g. a file's bytes).
    Fingerprint &text(const std::string &s)
    {
        w_.text(s);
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

void addOptions(Fingerprint &f, const DecompositionOptions &o)
{
    f.field(static_cast<int>(o.fallback)).field(o.minThickness);
    f.field(static_cast<std::uint64_t>(o.maxExactFaces)).field(o.exactSeconds);
    f.field(static_cast<std::uint64_t>(o.coverResolution)).field(o.margin);
}

void addOptions(Fingerprint &f, const FootprintOptions &o)
{
    f.field(o.minThickness);
}

template <class Options> Fingerprint fingerprint(char kind, const TriangleMesh &mesh, const Options &o)
{
    Fingerprint f(kind);
    addOptions(f, o);
    f.mesh(mesh);
    return f;
}

Fingerprint fingerprint(const TriangleMesh &mesh, const DecompositionOptions &o)
{
    return fingerprint('3', mesh, o);
}

Fingerprint fingerprint(const TriangleMesh &mesh, const FootprintOptions &o)
{
    return fingerprint('2', mesh, o);
}

/// The identity of a mesh file's decomposition: the options, the repair options, the placement, the
/// reader's version, the file's extension (it chooses the reader) and the file's bytes.
template <class Options>
Fingerprint fileFingerprint(char kind, const std::string &bytes, const std::string &path,
                            const MeshPlacement &placement, const RepairOptions &repair, const Options &o)
{
    Fingerprint f(kind);
    addOptions(f, o);
    f.field(static_cast<std::uint8_t>(repair.enabled ? 1 : 0)).field(repair.weldTolerance);
    f.field(static_cast<std::uint64_t>(repair.maxHoleEdges)).field(repair.maxHoleSize);
    f.field(placement.scale);
    for (int i = 0; i < 3; ++i)
        f.field(placement.translation[i]).field(placement.rotationRpy[i]);
    f.text(meshReaderVersion()).text(fs::path(path).extension().string()).text(bytes);
    return f;
}

/// The bytes of \a file; false if it cannot be read.
bool readBytes(const std::string &file, std::string &bytes)
{
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in)
        return false;
    const std::streamoff size = in.tellg();
    if (size < 0)
        return false;
    bytes.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(bytes.data(), size);
    return static_cast<bool>(in) && in.gcount() == size;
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
    void doubles(double *out, std::size_t n)
    {
        if (n > (buf.size() - pos) / sizeof(double))
            throw std::runtime_error("truncated");
        std::memcpy(out, buf.data() + pos, n * sizeof(double));
        pos += n * sizeof(double);
    }
    std::vector<ConvexPolytope> parts()
    {
        std::vector<ConvexPolytope> out(count(12));
        for (auto &p : out)
        {
            const auto d = value<std::uint32_t>(), f = value<std::uint32_t>(), nv = value<std::uint32_t>();
            if ((d != 2 && d != 3) || f == 0 || nv == 0 || f > buf.size() || nv > buf.size())
                throw std::runtime_error("bad part");
            Eigen::MatrixXd N(f, d);
            Eigen::VectorXd b(f);
            doubles(N.data(), static_cast<std::size_t>(f) * d);
            doubles(b.data(), f);
            need(static_cast<std::size_t>(nv) * d * sizeof(double));
            std::vector<Eigen::VectorXd> v(nv, Eigen::VectorXd(d));
            for (auto &x : v)
                doubles(x.data(), d);
            p = ConvexPolytope(std::move(N), std::move(b),
                               std::move(v)); // validates (finite, non-zero normals)
        }
        return out;
    }
    TriangleMesh mesh()
    {
        TriangleMesh m;
        m.vertices.resize(count(3 * sizeof(double)));
        for (auto &v : m.vertices)
            doubles(v.data(), 3);
        m.triangles.resize(count(sizeof(m.triangles[0])));
        need(m.triangles.size() * sizeof(m.triangles[0]));
        std::memcpy(m.triangles.data(), buf.data() + pos, m.triangles.size() * sizeof(m.triangles[0]));
        pos += m.triangles.size() * sizeof(m.triangles[0]);
        const auto n = static_cast<int>(m.vertices.size());
        for (const auto &t : m.triangles)
            for (int i : t)
                if (i < 0 || i >= n)
                    throw std::runtime_error("bad triangle");
        return m;
    }
};

std::uint64_t checksum(const std::string &payload)
{
    Hasher h;
    h.bytes(payload.data(), payload.size());
    return h.first();
}

/// The payload of a cache file (false if there is none), or throws std::runtime_error if it is
/// corrupted or holds another input.
bool readPayload(const std::string &file, const std::string &fingerprint, std::string &payload)
{
    std::string all;
    if (!readBytes(file, all))
        return false;
    Reader r{all};
    r.need(sizeof(kMagic));
    if (std::memcmp(all.data(), kMagic, sizeof(kMagic)) != 0)
        throw std::runtime_error("not a gbt cache file");
    r.pos = sizeof(kMagic);
    if (r.value<std::uint32_t>() != kFormatVersion)
        throw std::runtime_error("other format version");
    const std::size_t n = r.count(1);
    if (n != fingerprint.size() || std::memcmp(all.data() + r.pos, fingerprint.data(), n) != 0)
        throw std::runtime_error("fingerprint mismatch: the file holds another mesh or other options");
    r.pos += n;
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

void write(Writer &w, const Decomposition &d)
{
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
}

void read(Reader &r, Decomposition &d)
{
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
}

void write(Writer &w, const Footprint &f)
{
    w.parts(f.parts);
    const FootprintReport &r = f.report;
    for (std::size_t v : {r.triangles, r.edgeOn, r.covered, r.points, r.polygons, r.holes, r.parts})
        w.value(static_cast<std::uint64_t>(v));
    w.value(r.area);
    w.value(r.seconds);
}

void read(Reader &r, Footprint &f)
{
    f.parts = r.parts();
    FootprintReport &p = f.report;
    for (std::size_t *v : {&p.triangles, &p.edgeOn, &p.covered, &p.points, &p.polygons, &p.holes, &p.parts})
        *v = r.value<std::uint64_t>();
    p.area = r.value<double>();
    p.seconds = r.value<double>();
    if (p.parts != f.parts.size())
        throw std::runtime_error("part count mismatch");
}

/// The fields of every ComponentRepair, in one order for write() and read().
template <class C, class F> void repairFields(C &c, F field)
{
    for (auto *v : {&c.mergedPoints, &c.degenerate, &c.duplicates, &c.tJunctions, &c.flipped, &c.stitched,
                    &c.holesFilled, &c.holeTriangles})
        field(*v);
}

void write(Writer &w, const RepairReport &r)
{
    w.value(static_cast<std::uint64_t>(r.components.size()));
    for (const auto &c : r.components)
    {
        repairFields(c, [&](std::size_t v) { w.value(static_cast<std::uint64_t>(v)); });
        w.value(static_cast<std::uint8_t>((c.closed ? 1 : 0) | (c.closedByRepair ? 2 : 0)));
    }
    w.value(r.tolerance);
    w.value(r.maxDisplacement);
    w.value(static_cast<std::uint64_t>(r.isolatedSlivers));
    w.value(r.seconds);
}

void read(Reader &r, RepairReport &report)
{
    report.components.resize(r.count(8 * 8 + 1));
    for (auto &c : report.components)
    {
        repairFields(c, [&](std::size_t &v) { v = r.value<std::uint64_t>(); });
        const auto flags = r.value<std::uint8_t>();
        c.closed = (flags & 1) != 0;
        c.closedByRepair = (flags & 2) != 0;
    }
    report.tolerance = r.value<double>();
    report.maxDisplacement = r.value<double>();
    report.isolatedSlivers = r.value<std::uint64_t>();
    report.seconds = r.value<double>();
}

/// A result as a payload.
template <class Result> std::string encode(const Result &result)
{
    Writer w;
    write(w, result);
    return w.buf;
}

/// A payload as a result; throws std::runtime_error unless it is exactly one result.
template <class Result> Result decode(const std::string &payload)
{
    Reader r{payload};
    Result result;
    read(r, result);
    if (r.pos != payload.size())
        throw std::runtime_error("trailing bytes");
    return result;
}

/// The other files a mesh file's reader opened (names relative to the mesh file's folder) and
/// their bytes: a hit needs them unchanged.
struct Dependencies
{
    std::vector<std::pair<std::string, std::string>> files;

    Dependencies() = default;
    Dependencies(const std::string &path, const std::vector<std::string> &opened)
    {
        const fs::path folder = fs::absolute(fs::path(path)).parent_path();
        for (const auto &f : opened)
        {
            std::string bytes;
            if (!readBytes(f, bytes))
                throw std::runtime_error("cannot read " + f + ", which " + path + " refers to");
            files.emplace_back(fs::absolute(fs::path(f)).lexically_relative(folder).generic_string(), std::move(bytes));
        }
    }
    /// Throws std::runtime_error if a file differs from its stored bytes now.
    void check(const std::string &path) const
    {
        const fs::path folder = fs::absolute(fs::path(path)).parent_path();
        for (const auto &[name, bytes] : files)
        {
            std::string now;
            if (!readBytes((folder / name).string(), now) || now != bytes)
                throw std::runtime_error(name + ", which the mesh file refers to, has changed");
        }
    }
};

void write(Writer &w, const Dependencies &d)
{
    w.value(static_cast<std::uint64_t>(d.files.size()));
    for (const auto &[name, bytes] : d.files)
    {
        w.text(name);
        w.text(bytes);
    }
}

void read(Reader &r, Dependencies &d)
{
    d.files.resize(r.count(16));
    for (auto &[name, bytes] : d.files)
    {
        name = r.text();
        bytes = r.text();
    }
}

/// A mesh file's result: its dependencies, the repaired mesh, the repair report and what was made
/// of the mesh (Body: Decomposition or Footprint).
template <class Loaded> struct FileResult
{
    Dependencies dependencies;
    Loaded loaded;
};

Decomposition &body(MeshDecomposition &m)
{
    return m.decomposition;
}
const Decomposition &body(const MeshDecomposition &m)
{
    return m.decomposition;
}
Footprint &body(MeshFootprint &m)
{
    return m.footprint;
}
const Footprint &body(const MeshFootprint &m)
{
    return m.footprint;
}

template <class Loaded> void write(Writer &w, const FileResult<Loaded> &f)
{
    write(w, f.dependencies);
    w.mesh(f.loaded.mesh);
    write(w, f.loaded.repair);
    write(w, body(f.loaded));
}

template <class Loaded> void read(Reader &r, FileResult<Loaded> &f)
{
    read(r, f.dependencies);
    f.loaded.mesh = r.mesh();
    read(r, f.loaded.repair);
    read(r, body(f.loaded));
}

/// Loads from the cache (a hit also needs \a accept(result) not to throw) or computes and stores.
template <class Result, class Compute, class Accept>
Result cached(const std::string &directory, const Fingerprint &id, bool *hit, Compute compute, Accept accept)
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
            Result r = decode<Result>(payload);
            accept(r);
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

template <class Result>
Result cached(const std::string &directory, const Fingerprint &id, bool *hit, const std::function<Result()> &compute)
{
    return cached<Result>(directory, id, hit, compute, [](const Result &) {});
}

/// The file-keyed cache of decomposeFile() and footprintFile(): \a make(mesh, repair) makes the
/// result of the loaded mesh.
template <class Loaded, class Options, class Make>
Loaded cachedFile(const std::string &directory, char kind, const std::string &path, const MeshPlacement &placement,
                  const RepairOptions &repair, const Options &options, bool *hit, Make make)
{
    using Result = FileResult<Loaded>;
    const auto compute = [&]
    {
        Result r;
        std::vector<std::string> opened;
        r.loaded.mesh = loadMesh(path, placement, repair, &r.loaded.repair, &opened);
        r.dependencies = Dependencies(path, opened);
        body(r.loaded) = make(r.loaded.mesh, r.loaded.repair);
        return r;
    };
    std::string bytes;
    if (directory.empty() || !readBytes(path, bytes))
    {
        if (hit != nullptr)
            *hit = false;
        return compute().loaded; // an unreadable file: loadMesh() names the reason
    }
    const Fingerprint id = fileFingerprint(kind, bytes, path, placement, repair, options);
    bytes.clear();
    bytes.shrink_to_fit();
    return cached<Result>(directory, id, hit, compute, [&](const Result &r) { r.dependencies.check(path); }).loaded;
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
    return cached<Decomposition>(directory_, fingerprint(mesh, options), hit,
                                 std::function<Decomposition()>([&] { return decomposeMesh(mesh, options); }));
}

Footprint DecompositionCache::footprint(const TriangleMesh &mesh, const FootprintOptions &options, bool *hit)
{
    return cached<Footprint>(directory_, fingerprint(mesh, options), hit,
                             std::function<Footprint()>([&] { return footprintPartition(mesh, options); }));
}

MeshDecomposition DecompositionCache::decomposeFile(const std::string &path, const MeshPlacement &placement,
                                                    const RepairOptions &repair, const DecompositionOptions &options,
                                                    bool *hit)
{
    return cachedFile<MeshDecomposition>(directory_, 'M', path, placement, repair, options, hit,
                                         [&](const TriangleMesh &mesh, const RepairReport &report)
                                         {
                                             DecompositionOptions o = options;
                                             o.margin = std::max(o.margin, report.maxDisplacement);
                                             return decomposeMesh(mesh, o);
                                         });
}

MeshFootprint DecompositionCache::footprintFile(const std::string &path, const MeshPlacement &placement,
                                                const RepairOptions &repair, const FootprintOptions &options, bool *hit)
{
    return cachedFile<MeshFootprint>(directory_, 'F', path, placement, repair, options, hit,
                                     [&](const TriangleMesh &mesh, const RepairReport &)
                                     { return footprintPartition(mesh, options); });
}
} // namespace gbt::geometry
