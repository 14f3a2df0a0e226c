#include <lucent/io/open.h>
#include <lucent/ultrasound/tracked_sequence.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <set>
#include <string_view>

namespace lucent::ultrasound {
namespace fs = std::filesystem;

namespace {

// Sequence headers grow with the frame count (about 700 bytes a frame); this allows ~90000
// frames and keeps a file without a header end from being read without bound.
constexpr std::size_t kMaxHeaderBytes = 64u << 20;
constexpr std::size_t kMaxLineBytes = 1u << 20;

struct HeaderField {
    std::string key, value;
    int line = 0;
};

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

// The "Key = Value" lines of a MetaImage header (up to ElementDataFile) or the "key:=value"
// lines of a NRRD header (up to the blank line), keys in their stored case.
Result<std::vector<HeaderField>> readHeaderFields(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::NotFound, "cannot open the file", path);
    std::vector<HeaderField> fields;
    std::string line;
    std::size_t bytes = 0;
    bool nrrd = false;
    // getline with a bound: a binary file (NIfTI, DICOM) may have no newline for megabytes.
    const auto nextLine = [&]() {
        line.clear();
        for (int c; (c = in.get()) != EOF;) {
            if (c == '\n' || line.size() >= kMaxLineBytes)
                return true;
            line.push_back(char(c));
        }
        return !line.empty();
    };
    for (int n = 1; nextLine(); ++n) {
        bytes += line.size() + 1;
        if (bytes > kMaxHeaderBytes)
            return makeError(ErrorCode::InvalidFormat, "the header is longer than 64 MiB", path);
        if (line.size() >= kMaxLineBytes) {
            return makeError(ErrorCode::InvalidFormat,
                             "header line " + std::to_string(n) + " is longer than 1 MiB", path);
        }
        if (n == 1 && line.rfind("NRRD", 0) == 0) {
            nrrd = true;
            continue;
        }

        const std::string_view text = trim(line);
        if (nrrd && text.empty())
            break;
        if (nrrd && text.front() == '#')
            continue;
        const std::size_t sep = text.find(nrrd ? ":=" : "=");
        if (sep == std::string_view::npos)
            continue;
        HeaderField field{std::string(trim(text.substr(0, sep))),
                          std::string(trim(text.substr(sep + (nrrd ? 2 : 1)))), n};
        const bool last = !nrrd && field.key == "ElementDataFile";
        fields.push_back(std::move(field));
        if (last)
            break;
    }
    return fields;
}

Error badField(const HeaderField& field, const std::string& problem, const fs::path& path) {
    return makeError(ErrorCode::InvalidFormat,
                     "header line " + std::to_string(field.line) + ": " + field.key + " " + problem,
                     path);
}

Result<Affine3> parseMatrix(const HeaderField& field, const fs::path& path) {
    double m[16];
    std::string_view rest = field.value;
    for (double& v : m) {
        rest = trim(rest);
        const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), v);
        if (ec != std::errc() || !std::isfinite(v))
            return badField(field, "is not 16 finite numbers", path);
        rest.remove_prefix(std::size_t(end - rest.data()));
    }
    if (!trim(rest).empty())
        return badField(field, "has more than 16 numbers", path);
    if (std::abs(m[12]) > 1e-9 || std::abs(m[13]) > 1e-9 || std::abs(m[14]) > 1e-9 ||
        std::abs(m[15] - 1) > 1e-9)
        return badField(field, "is not an affine matrix (its last row must be 0 0 0 1)", path);
    Affine3 a;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) a.linear.m[r][c] = m[4 * r + c];
    }
    a.translation = {m[3], m[7], m[11]};
    return a;
}

// Frame fields: "Seq_Frame0012_ProbeToTrackerTransform" -> (12, "ProbeToTrackerTransform").
std::optional<std::pair<std::int64_t, std::string_view>> frameField(std::string_view key) {
    constexpr std::string_view prefix = "Seq_Frame";
    if (key.substr(0, prefix.size()) != prefix)
        return std::nullopt;
    key.remove_prefix(prefix.size());
    std::int64_t index = -1;
    const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), index);
    if (ec != std::errc() || end == key.data() || end == key.data() + key.size() || *end != '_')
        return std::nullopt;
    return std::pair{index, key.substr(std::size_t(end - key.data()) + 1)};
}

bool endsWith(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// Flips frames stored in another orientation into MF (x marked side, y far).
void flipIntoMf(Volume& images, bool flipX, bool flipY) {
    const Vec3i d = images.dims();
    visitVoxels(images, [&](auto voxels) {
        auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> auto& {
            return voxels[std::size_t(images.linearIndex(i, j, k))];
        };
        for (std::int64_t k = 0; k < d.z; ++k) {
            for (std::int64_t j = 0; j < d.y; ++j) {
                for (std::int64_t i = 0; flipX && i < d.x / 2; ++i)
                    std::swap(at(i, j, k), at(d.x - 1 - i, j, k));
            }
            for (std::int64_t j = 0; flipY && j < d.y / 2; ++j) {
                for (std::int64_t i = 0; i < d.x; ++i)
                    std::swap(at(i, j, k), at(i, d.y - 1 - j, k));
            }
        }
    });
}

}  // namespace

std::vector<std::string> TrackedSequence::transformNames() const {
    std::set<std::string> names;
    for (const TrackedFrame& frame : frames) {
        for (const FrameTransform& t : frame.transforms) names.insert(t.from + "To" + t.to);
        names.insert(frame.invalidTransforms.begin(), frame.invalidTransforms.end());
    }
    return {names.begin(), names.end()};
}

std::optional<std::pair<std::string, std::string>> splitTransformName(const std::string& name) {
    for (std::size_t at = name.find("To", 1); at != std::string::npos;
         at = name.find("To", at + 1)) {
        if (at + 2 < name.size() && std::isupper(static_cast<unsigned char>(name[at + 2])))
            return std::pair{name.substr(0, at), name.substr(at + 2)};
    }
    return std::nullopt;
}

bool isTrackedSequence(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return false;
    // Only text headers are scanned (a NIfTI's voxels may hold '=' and no newline).
    const auto format = io::detectFormat(path);
    if (!format || (*format != io::Format::MetaImage && *format != io::Format::Nrrd))
        return false;
    auto fields = readHeaderFields(path);
    if (!fields)
        return false;
    return std::any_of(fields->begin(), fields->end(),
                       [](const HeaderField& f) { return frameField(f.key).has_value(); });
}

Result<TrackedSequence> readTrackedSequence(const fs::path& path, const io::ReadOptions& options) {
    // io::open first: it refuses FIFOs, devices and folders before anything reads them.
    LUCENT_ASSIGN_OR_RETURN(Volume images, io::open(path, options));
    LUCENT_ASSIGN_OR_RETURN(std::vector<HeaderField> fields, readHeaderFields(path));
    const std::int64_t frameCount = images.dims().z;
    TrackedSequence seq;
    seq.frames.resize(std::size_t(frameCount));
    std::vector<bool> tracked(std::size_t(frameCount), false);
    std::map<std::string, const HeaderField*> statusOf;  // "Seq_Frame0000_ProbeToTracker"
    for (const HeaderField& field : fields) {
        if (field.key == "UltrasoundImageOrientation")
            seq.storedOrientation = field.value;
        const auto parsed = frameField(field.key);
        if (!parsed)
            continue;
        const auto [index, name] = *parsed;
        if (index < 0 || index >= frameCount)
            return badField(
                field,
                "names a frame past the " + std::to_string(frameCount) + " frames of the images",
                path);
        TrackedFrame& frame = seq.frames[std::size_t(index)];
        if (name == "Timestamp") {
            const char* begin = field.value.data();
            const auto [end, ec] =
                std::from_chars(begin, begin + field.value.size(), frame.timestampS);
            if (ec != std::errc() || !std::isfinite(frame.timestampS))
                return badField(field, "is not a number", path);
        } else if (name == "ImageStatus") {
            frame.imageOk = field.value == "OK";
        } else if (endsWith(name, "TransformStatus")) {
            statusOf[field.key.substr(0, field.key.size() - 6)] = &field;
        }
    }
    for (const HeaderField& field : fields) {
        const auto parsed = frameField(field.key);
        if (!parsed || !endsWith(parsed->second, "Transform"))
            continue;
        const std::string name(parsed->second.substr(0, parsed->second.size() - 9));
        const auto ends = splitTransformName(name);
        if (!ends)
            return badField(field, "does not name two coordinate frames (FromToTo)", path);
        TrackedFrame& frame = seq.frames[std::size_t(parsed->first)];
        const auto status = statusOf.find(field.key);
        if (status != statusOf.end() && status->second->value != "OK") {
            frame.invalidTransforms.push_back(name);
            continue;
        }
        LUCENT_ASSIGN_OR_RETURN(Affine3 matrix, parseMatrix(field, path));
        frame.transforms.push_back({ends->first, ends->second, matrix});
        tracked[std::size_t(parsed->first)] = true;
    }
    if (frameCount == 0 || std::none_of(tracked.begin(), tracked.end(), [](bool t) { return t; }))
        return makeError(
            ErrorCode::InvalidFormat,
            "is not a tracked sequence: no frame has tracking (a Seq_FrameNNNN_...Transform field)",
            path);
    const std::string& o = seq.storedOrientation;
    const bool flipX = !o.empty() && (o[0] == 'U' || o[0] == 'u');
    const bool flipY = o.size() > 1 && (o[1] == 'N' || o[1] == 'n');
    if (flipX || flipY)
        flipIntoMf(images, flipX, flipY);
    seq.images = std::make_shared<const Volume>(std::move(images));
    return seq;
}

}  // namespace lucent::ultrasound
