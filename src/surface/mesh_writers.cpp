// Binary STL, binary little-endian PLY and OBJ, written through a temporary file that is
// renamed into place only once everything was written and flushed.
#include <lucent/io/file_util.h>
#include <lucent/surface/mesh_writers.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

namespace lucent::surface {

namespace {

static_assert(std::endian::native == std::endian::little,
              "mesh writers assume a little-endian host");

// Buffers small writes in front of io::AtomicFile (temporary + rename for a regular file,
// in place for a device or FIFO, every write checked).
class AtomicWriter {
public:
    explicit AtomicWriter(std::filesystem::path path) : path_(std::move(path)) {
        auto file = io::AtomicFile::create(path_);
        if (file) {
            file_.emplace(std::move(file).value());
            buffer_.reserve(kBufferBytes);
        } else {
            error_ = std::move(file).error();
        }
    }
    AtomicWriter(const AtomicWriter&) = delete;
    AtomicWriter& operator=(const AtomicWriter&) = delete;

    bool opened() const { return file_.has_value(); }

    void write(const void* data, std::size_t bytes) {
        const auto* p = static_cast<const char*>(data);
        buffer_.insert(buffer_.end(), p, p + bytes);
        if (buffer_.size() >= kBufferBytes)
            flush();
    }
    void write(std::string_view text) { write(text.data(), text.size()); }
    template <class T>
    void writePod(const T& value) {
        write(&value, sizeof(T));
    }

    Result<void> commit() {
        flush();
        return file_->commit();
    }

    Error openError() const { return *error_; }

private:
    static constexpr std::size_t kBufferBytes = 1 << 20;

    void flush() {
        if (!buffer_.empty())
            file_->write(std::as_bytes(std::span(buffer_.data(), buffer_.size())));
        buffer_.clear();
    }

    std::filesystem::path path_;
    std::optional<io::AtomicFile> file_;
    std::optional<Error> error_;
    std::vector<char> buffer_;
};

Result<void> checkMesh(const Mesh& mesh, const std::filesystem::path& path) {
    if (mesh.empty())
        return makeError(ErrorCode::InvalidArgument, "refusing to write an empty mesh", path);
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
        return makeError(ErrorCode::Internal,
                         "mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                             std::to_string(mesh.positions.size()) + " vertices",
                         path);
    }
    return {};
}

Vec3f faceNormal(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
    return normalize(cross(b - a, c - a));
}

// One OBJ line assembled in a fixed buffer (no allocation per line).
class Line {
public:
    void clear() { size_ = 0; }
    void text(std::string_view t) {
        std::memcpy(buffer_ + size_, t.data(), t.size());
        size_ += t.size();
    }
    template <class T>
    void number(T v) {
        const auto r = std::to_chars(buffer_ + size_, buffer_ + sizeof buffer_, v);
        size_ = std::size_t(r.ptr - buffer_);
    }
    std::string_view view() const { return {buffer_, size_}; }

private:
    char buffer_[256] = {};
    std::size_t size_ = 0;
};

}  // namespace

std::optional<MeshFormat> meshFormatFromPath(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".stl")
        return MeshFormat::Stl;
    if (ext == ".ply")
        return MeshFormat::Ply;
    if (ext == ".obj")
        return MeshFormat::Obj;
    return std::nullopt;
}

Result<void> writeStl(const Mesh& mesh, const std::filesystem::path& path) {
    LUCENT_TRY(checkMesh(mesh, path));
    if (mesh.triangleCount() > 0xffffffffull) {
        return makeError(ErrorCode::TooLarge, "binary STL holds at most 2^32-1 triangles", path);
    }
    AtomicWriter out(path);
    if (!out.opened())
        return out.openError();
    char header[80] = {};
    std::snprintf(header, sizeof header, "lucent binary STL, LPS/RAS millimetres");
    out.write(header, sizeof header);
    out.writePod(std::uint32_t(mesh.triangleCount()));
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const Vec3f& a = mesh.positions[mesh.indices[3 * t]];
        const Vec3f& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec3f& c = mesh.positions[mesh.indices[3 * t + 2]];
        const Vec3f n = faceNormal(a, b, c);
        const float record[12] = {n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
        out.write(record, sizeof record);
        out.writePod(std::uint16_t(0));
    }
    return out.commit();
}

Result<void> writePly(const Mesh& mesh, const std::filesystem::path& path) {
    LUCENT_TRY(checkMesh(mesh, path));
    const bool normals = !mesh.normals.empty();
    AtomicWriter out(path);
    if (!out.opened())
        return out.openError();
    std::string header =
        "ply\nformat binary_little_endian 1.0\ncomment lucent isosurface, millimetres\n";
    header += "element vertex " + std::to_string(mesh.vertexCount()) + "\n";
    header += "property float x\nproperty float y\nproperty float z\n";
    if (normals)
        header += "property float nx\nproperty float ny\nproperty float nz\n";
    header += "element face " + std::to_string(mesh.triangleCount()) + "\n";
    header += "property list uchar uint vertex_indices\nend_header\n";
    out.write(header);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        out.writePod(mesh.positions[v]);
        if (normals)
            out.writePod(mesh.normals[v]);
    }
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        out.writePod(std::uint8_t(3));
        out.write(&mesh.indices[3 * t], 3 * sizeof(std::uint32_t));
    }
    return out.commit();
}

Result<void> writeObj(const Mesh& mesh, const std::filesystem::path& path) {
    LUCENT_TRY(checkMesh(mesh, path));
    const bool normals = !mesh.normals.empty();
    AtomicWriter out(path);
    if (!out.opened())
        return out.openError();
    out.write("# lucent isosurface, millimetres\n");
    Line line;
    const auto vector = [&](std::string_view tag, const Vec3f& v) {
        line.clear();
        line.text(tag);
        line.number(v.x);
        line.text(" ");
        line.number(v.y);
        line.text(" ");
        line.number(v.z);
        line.text("\n");
        out.write(line.view());
    };
    for (const Vec3f& p : mesh.positions) vector("v ", p);
    if (normals) {
        for (const Vec3f& n : mesh.normals) vector("vn ", n);
    }
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        line.clear();
        line.text("f");
        for (int c = 0; c < 3; ++c) {
            const std::uint64_t id = std::uint64_t(mesh.indices[3 * t + std::size_t(c)]) + 1;
            line.text(" ");
            line.number(id);
            if (normals) {
                line.text("//");
                line.number(id);
            }
        }
        line.text("\n");
        out.write(line.view());
    }
    return out.commit();
}

Result<void> writeMesh(const Mesh& mesh, const std::filesystem::path& path) {
    const auto format = meshFormatFromPath(path);
    if (!format) {
        return makeError(ErrorCode::InvalidArgument,
                         "unknown mesh extension '" + path.extension().string() +
                             "' (expected .stl, .ply or .obj)",
                         path);
    }
    switch (*format) {
        case MeshFormat::Stl:
            return writeStl(mesh, path);
        case MeshFormat::Ply:
            return writePly(mesh, path);
        case MeshFormat::Obj:
            break;
    }
    return writeObj(mesh, path);
}

}  // namespace lucent::surface
