#include "gbt/geometry/DecompositionCache.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <ompl/util/Console.h>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <sys/mman.h>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>

namespace gbt::geometry
{
namespace
{
namespace fs = std::filesystem;

/// Bump whenever the file layout or the meaning of a decomposition changes (6: parts grown by a
/// margin hold the vertices of their grown faces, no longer those of the faces before growing).
constexpr std::uint32_t kFormatVersion = 6;
/// Kinds of cache entry of decomposeFile() and footprintFile().
constexpr char kFileKind3 = 'M', kFileKind2 = 'F';
constexpr char kMagic[8] = {'G', 'B', 'T', 'D', 'C', 'A', 'C', 'H'};

/// Bytes read in one go when a file is streamed (hashed or compared).
constexpr std::size_t kChunk = 1 << 16;

/// Two independent 64-bit hashes (a multiply-xor and a multiply-rotate mix) over a stream of
/// bytes, eight at a time (~1 GB/s: a 10 MB mesh file costs ~10 ms). The result depends on the
/// bytes only, not on how they were split into calls of update().
class Hasher
{
public:
    void update(const void *data, std::size_t n)
    {
        const auto *p = static_cast<const unsigned char *>(data);
        length_ += n;
        if (pending_ > 0) // complete the word begun by the previous call
        {
            const std::size_t m = std::min(n, 8 - pending_);
            std::memcpy(word_ + pending_, p, m);
            pending_ += m;
            p += m;
            n -= m;
            if (pending_ < 8)
                return; // all of it went into the unfinished word
            mix(load(word_));
            pending_ = 0;
        }
        for (; n >= 8; p += 8, n -= 8)
            mix(load(p));
        std::memcpy(word_, p, n);
        pending_ = n;
    }
    template <class T> void value(const T &v) { update(&v, sizeof(T)); }
    /// The hash of everything so far as 32 hex digits.
    std::string hex() const
    {
        const auto [a, b] = finish();
        std::ostringstream s;
        s << std::hex << std::setfill('0') << std::setw(16) << a << std::setw(16) << b;
        return s.str();
    }
    /// The first 64-bit hash of everything so far.
    std::uint64_t first() const { return finish().first; }

private:
    static std::uint64_t load(const unsigned char *p)
    {
        std::uint64_t w;
        std::memcpy(&w, p, 8);
        return w;
    }
    void mix(std::uint64_t w) { mix(w, a_, b_); }
    static void mix(std::uint64_t w, std::uint64_t &a, std::uint64_t &b)
    {
        a = (a ^ w) * 0x100000001b3ULL;
        a ^= a >> 32;
        b = (b + w) * 0x9e3779b97f4a7c15ULL;
        b = (b << 31) | (b >> 33);
    }
    /// The hashes with the last partial word and the total length mixed in (so that trailing
    /// zeros count).
    std::pair<std::uint64_t, std::uint64_t> finish() const
    {
        std::uint64_t a = a_, b = b_, tail = 0;
        for (std::size_t i = 0; i < pending_; ++i)
            tail = (tail << 8) | word_[i];
        mix(tail, a, b);
        mix(length_, a, b);
        return {a, b};
    }
    std::uint64_t a_{0xcbf29ce484222325ULL}, b_{0x84222325cbf29ce4ULL}, length_{0};
    unsigned char word_[8]{};
    std::size_t pending_{0};
};

/// An open file descriptor, closed on destruction.
class FileHandle
{
public:
    explicit FileHandle(const std::string &file) : fd_(::open(file.c_str(), O_RDONLY | O_CLOEXEC)) {}
    ~FileHandle()
    {
        if (fd_ >= 0)
            ::close(fd_);
    }
    FileHandle(const FileHandle &) = delete;
    FileHandle &operator=(const FileHandle &) = delete;
    int fd() const { return fd_; }
    /// The file's size; false if it is not open or not a regular file.
    bool size(std::size_t &n) const
    {
        struct stat st
        {
        };
        if (fd_ < 0 || ::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode))
            return false;
        n = static_cast<std::size_t>(st.st_size);
        return true;
    }
    /// Reads up to \a n bytes; -1 on an error.
    long read(char *out, std::size_t n) const
    {
        for (;;)
        {
            const ssize_t got = ::read(fd_, out, n);
            if (got >= 0 || errno != EINTR)
                return static_cast<long>(got);
        }
    }

private:
    int fd_;
};

/// Streams \a file through \a f(data, n) (false: stop) after \a start(size); true if every byte
/// was read, exactly as many as the file's size when it was opened, and neither callback stopped.
/// Uses one small buffer: no copy of the whole file is made.
template <class Start, class F> bool streamFile(const std::string &file, Start start, F f)
{
    const FileHandle in(file);
    std::size_t size = 0;
    if (!in.size(size) || !start(size))
        return false;
    ::posix_fadvise(in.fd(), 0, 0, POSIX_FADV_SEQUENTIAL);
    std::unique_ptr<char[]> buf(new char[kChunk]);
    std::size_t total = 0;
    for (;;)
    {
        const long got = in.read(buf.get(), kChunk);
        if (got < 0)
            return false;
        if (got == 0)
            return total == size;
        total += static_cast<std::size_t>(got);
        if (total > size || !f(buf.get(), static_cast<std::size_t>(got)))
            return false;
    }
}

/// True if \a file holds exactly the bytes [data, data + n).
bool fileEquals(const std::string &file, const char *data, std::size_t n)
{
    std::size_t at = 0;
    return streamFile(
        file, [&](std::size_t size) { return size == n; },
        [&](const char *chunk, std::size_t m)
        {
            const bool same = m <= n - at && std::memcmp(data + at, chunk, m) == 0;
            at += m;
            return same;
        });
}

/// The bytes of \a file; false if it cannot be read.
bool readBytes(const std::string &file, std::string &bytes)
{
    bytes.clear();
    return streamFile(
        file,
        [&](std::size_t size)
        {
            bytes.reserve(size);
            return true;
        },
        [&](const char *chunk, std::size_t m)
        {
            bytes.append(chunk, m);
            return true;
        });
}

/// A file's bytes, read-only: mapped into memory (no copy; the pages come from the page cache), or
/// read into an uninitialised buffer where mapping fails. For cache files only, which are replaced
/// by a rename and never written in place (a mapped file that another process truncated would
/// fault on access).
class FileBytes
{
public:
    explicit FileBytes(const std::string &file)
    {
        const FileHandle in(file);
        if (!in.size(size_))
            return;
        if (size_ == 0)
        {
            ok_ = true;
            return;
        }
        void *p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, in.fd(), 0);
        if (p != MAP_FAILED)
        {
            mapped_ = static_cast<const char *>(p);
            ok_ = true;
            return;
        }
        copy_.reset(new char[size_]);
        std::size_t at = 0;
        for (long got = 0; at < size_; at += static_cast<std::size_t>(got))
            if ((got = in.read(copy_.get() + at, size_ - at)) <= 0)
                return;
        ok_ = true;
    }
    ~FileBytes()
    {
        if (mapped_ != nullptr)
            ::munmap(const_cast<char *>(mapped_), size_);
    }
    FileBytes(const FileBytes &) = delete;
    FileBytes &operator=(const FileBytes &) = delete;
    /// Whether the file was read.
    bool ok() const { return ok_; }
    const char *data() const { return mapped_ != nullptr ? mapped_ : copy_.get(); }
    std::size_t size() const { return size_; }

private:
    const char *mapped_{nullptr};
    std::unique_ptr<char[]> copy_;
    std::size_t size_{0};
    bool ok_{false};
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

/// \brief The exact identity of a cached result: every byte it depends on (format version, kind,
/// options, placed mesh; for a mesh file, its length and bytes last). A cache file stores it in
/// full and a load compares it in full, so a file whose name (a 128-bit hash of the fingerprint)
/// collides never yields another mesh's parts. A mesh file's bytes are not held in memory: they
/// are streamed from the file for the hash and for the comparison. A new option that changes the
/// result must be added with field() in fingerprint() below.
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
        head_.value(v);
        return *this;
    }
    /// Appends the placed mesh: vertex positions and triangles, with their counts.
    Fingerprint &mesh(const TriangleMesh &m)
    {
        head_.mesh(m);
        return *this;
    }
    /// Appends a string with its length.
    Fingerprint &text(const std::string &s)
    {
        head_.text(s);
        return *this;
    }
    /// Ends the fingerprint with the length and the bytes of \a path, as they are when read.
    Fingerprint &file(const std::string &path)
    {
        file_ = path;
        return *this;
    }
    /// The file name stem: a hash of every byte (reads the file); false if the file cannot be read.
    bool key(std::string &out) const
    {
        Hasher h;
        h.update(head_.buf.data(), head_.buf.size());
        if (!file_.empty() && !streamFile(
                                  file_,
                                  [&](std::size_t size)
                                  {
                                      h.value(static_cast<std::uint64_t>(size));
                                      return true;
                                  },
                                  [&](const char *chunk, std::size_t n)
                                  {
                                      h.update(chunk, n);
                                      return true;
                                  }))
            return false;
        out = h.hex();
        return true;
    }
    /// Whether the \a n bytes at \a stored are this fingerprint, the file's bytes as they are now.
    bool matches(const char *stored, std::size_t n) const
    {
        const std::string &head = head_.buf;
        if (n < head.size() || std::memcmp(stored, head.data(), head.size()) != 0)
            return false;
        if (file_.empty())
            return n == head.size();
        std::uint64_t length = 0;
        if (n - head.size() < sizeof(length))
            return false;
        std::memcpy(&length, stored + head.size(), sizeof(length));
        const std::size_t at = head.size() + sizeof(length);
        return length == n - at && fileEquals(file_, stored + at, n - at);
    }
    /// Every byte (reads the file); false if the file cannot be read.
    bool bytes(std::string &out) const
    {
        out = head_.buf;
        std::string file;
        if (file_.empty())
            return true;
        if (!readBytes(file_, file))
            return false;
        Writer w;
        w.text(file);
        out += w.buf;
        return true;
    }

private:
    Writer head_;
    std::string file_;
};

/// The hash of \a bytes as 32 hex digits (Fingerprint::key() of a fingerprint of these bytes).
std::string hashHex(const std::string &bytes)
{
    Hasher h;
    h.update(bytes.data(), bytes.size());
    return h.hex();
}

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
Fingerprint fileFingerprint(char kind, const std::string &path, const MeshPlacement &placement,
                            const RepairOptions &repair, const Options &o)
{
    Fingerprint f(kind);
    addOptions(f, o);
    f.field(static_cast<std::uint8_t>(repair.enabled ? 1 : 0)).field(repair.weldTolerance);
    f.field(static_cast<std::uint64_t>(repair.maxHoleEdges)).field(repair.maxHoleSize);
    f.field(placement.scale);
    for (int i = 0; i < 3; ++i)
        f.field(placement.translation[i]).field(placement.rotationRpy[i]);
    f.text(meshReaderVersion()).text(fs::path(path).extension().string()).file(path);
    return f;
}

/// Bounds-checked binary reader over bytes it does not own; throws std::runtime_error on any
/// overrun or bad value.
struct Reader
{
    const char *data;
    std::size_t size;
    std::size_t pos{0};
    template <class T> T value()
    {
        T v;
        need(sizeof(T));
        std::memcpy(&v, data + pos, sizeof(T));
        pos += sizeof(T);
        return v;
    }
    void need(std::size_t n) const
    {
        if (n > size - pos)
            throw std::runtime_error("truncated");
    }
    std::size_t count(std::size_t itemBytes)
    {
        const auto n = value<std::uint64_t>();
        if (itemBytes > 0 && n > (size - pos) / itemBytes)
            throw std::runtime_error("bad count");
        return static_cast<std::size_t>(n);
    }
    /// A length-prefixed string, as a view of the bytes (valid as long as they are).
    std::string_view view()
    {
        const std::size_t n = count(1);
        const std::string_view s(data + pos, n);
        pos += n;
        return s;
    }
    std::string text() { return std::string(view()); }
    void doubles(double *out, std::size_t n)
    {
        if (n > (size - pos) / sizeof(double))
            throw std::runtime_error("truncated");
        if (n > 0)
            std::memcpy(out, data + pos, n * sizeof(double));
        pos += n * sizeof(double);
    }
    std::vector<ConvexPolytope> parts()
    {
        std::vector<ConvexPolytope> out(count(12));
        for (auto &p : out)
        {
            const auto d = value<std::uint32_t>(), f = value<std::uint32_t>(), nv = value<std::uint32_t>();
            if ((d != 2 && d != 3) || f == 0 || nv == 0 || f > size || nv > size)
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
        static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "vertices are stored as packed x, y, z");
        m.vertices.resize(count(sizeof(Eigen::Vector3d)));
        doubles(m.vertices.empty() ? nullptr : m.vertices.front().data(), 3 * m.vertices.size());
        m.triangles.resize(count(sizeof(m.triangles[0])));
        const std::size_t bytes = m.triangles.size() * sizeof(m.triangles[0]);
        need(bytes);
        if (bytes > 0)
            std::memcpy(m.triangles.data(), data + pos, bytes);
        pos += bytes;
        const auto n = static_cast<unsigned>(m.vertices.size());
        for (const auto &t : m.triangles)
            if (static_cast<unsigned>(t[0]) >= n || static_cast<unsigned>(t[1]) >= n ||
                static_cast<unsigned>(t[2]) >= n)
                throw std::runtime_error("bad triangle");
        return m;
    }
};

std::uint64_t checksum(const char *payload, std::size_t n)
{
    Hasher h;
    h.update(payload, n);
    return h.first();
}

/// The payload of the cache file \a bytes (a view of them) if it holds \a fingerprint; throws
/// std::runtime_error if it is not a valid cache file of this fingerprint.
std::string_view payloadOf(const FileBytes &bytes, const Fingerprint &fingerprint)
{
    Reader r{bytes.data(), bytes.size()};
    r.need(sizeof(kMagic));
    if (std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
        throw std::runtime_error("not a gbt cache file");
    r.pos = sizeof(kMagic);
    if (r.value<std::uint32_t>() != kFormatVersion)
        throw std::runtime_error("other format version");
    const std::string_view stored = r.view();
    if (!fingerprint.matches(stored.data(), stored.size()))
        throw std::runtime_error("fingerprint mismatch: the file holds another mesh or other options");
    const std::string_view payload = r.view();
    if (r.value<std::uint64_t>() != checksum(payload.data(), payload.size()) || r.pos != bytes.size())
        throw std::runtime_error("checksum mismatch");
    return payload;
}

void writeFile(const std::string &file, const std::string &fingerprint, const std::string &payload)
{
    Writer w;
    w.buf.append(kMagic, sizeof(kMagic));
    w.value(kFormatVersion);
    w.text(fingerprint);
    w.text(payload);
    w.value(checksum(payload.data(), payload.size()));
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
template <class Result> Result decode(std::string_view payload)
{
    Reader r{payload.data(), payload.size()};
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
    /// The files and their bytes as the reader found them (what is stored).
    std::vector<std::pair<std::string, std::string>> files;
    /// The files and their bytes as a cache file holds them (views of its bytes, valid while they
    /// are mapped).
    std::vector<std::pair<std::string, std::string_view>> stored;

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
    /// Throws std::runtime_error if a stored file differs from its bytes now.
    void check(const std::string &path) const
    {
        const fs::path folder = fs::absolute(fs::path(path)).parent_path();
        for (const auto &[name, bytes] : stored)
            if (!fileEquals((folder / name).string(), bytes.data(), bytes.size()))
                throw std::runtime_error(name + ", which the mesh file refers to, has changed");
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
    d.stored.resize(r.count(16));
    for (auto &[name, bytes] : d.stored)
    {
        name = r.text();
        bytes = r.view();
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

/// Loads from the cache (a hit also needs \a accept(result) not to throw; it runs while the cache
/// file is mapped) or computes and stores.
template <class Result, class Compute, class Accept>
Result cached(const std::string &directory, const Fingerprint &id, bool *hit, Compute compute, Accept accept)
{
    if (hit != nullptr)
        *hit = false;
    std::string key;
    if (directory.empty() || !id.key(key))
        return compute(); // no cache, or a mesh file that cannot be read: loadMesh() names the reason
    const std::string file = (fs::path(directory) / (key + ".gbtdc")).string();
    try
    {
        const FileBytes bytes(file);
        if (bytes.ok())
        {
            Result r = decode<Result>(payloadOf(bytes, id));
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
    // The fingerprint as it is before the computation; stored only if it is still so after it (a
    // mesh file rewritten meanwhile may have been read in either version).
    std::string stored;
    const bool readable = id.bytes(stored);
    Result r = compute();
    try
    {
        if (!readable || !id.matches(stored.data(), stored.size()))
            throw std::runtime_error("the mesh file changed while it was decomposed");
        writeFile((fs::path(directory) / (hashHex(stored) + ".gbtdc")).string(), stored, encode(r));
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
    const Fingerprint id = fileFingerprint(kind, path, placement, repair, options);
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

namespace
{
/// The cache file of \a id in \a directory ("" if there is no cache or its mesh file cannot be read).
std::string cacheFileOf(const std::string &directory, const Fingerprint &id)
{
    std::string key;
    if (directory.empty() || !id.key(key))
        return "";
    return (fs::path(directory) / (key + ".gbtdc")).string();
}
} // namespace

std::string DecompositionCache::fileFor(const TriangleMesh &mesh, const DecompositionOptions &options) const
{
    return cacheFileOf(directory_, fingerprint(mesh, options));
}

std::string DecompositionCache::fileFor(const TriangleMesh &mesh, const FootprintOptions &options) const
{
    return cacheFileOf(directory_, fingerprint(mesh, options));
}

std::string DecompositionCache::fileFor(const std::string &path, const MeshPlacement &placement,
                                        const RepairOptions &repair, const DecompositionOptions &options) const
{
    return cacheFileOf(directory_, fileFingerprint(kFileKind3, path, placement, repair, options));
}

std::string DecompositionCache::fileFor(const std::string &path, const MeshPlacement &placement,
                                        const RepairOptions &repair, const FootprintOptions &options) const
{
    return cacheFileOf(directory_, fileFingerprint(kFileKind2, path, placement, repair, options));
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
    return cachedFile<MeshDecomposition>(directory_, kFileKind3, path, placement, repair, options, hit,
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
    return cachedFile<MeshFootprint>(directory_, kFileKind2, path, placement, repair, options, hit,
                                     [&](const TriangleMesh &mesh, const RepairReport &)
                                     { return footprintPartition(mesh, options); });
}
} // namespace gbt::geometry
