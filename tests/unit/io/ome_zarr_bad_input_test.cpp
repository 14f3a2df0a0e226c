// Hostile and broken OME-Zarr folders, written by hand: every one is refused with one line
// naming the file, before anything large is allocated.
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>
#include <support/test_support.h>

#include "ome_zarr_test_util.h"

namespace lucent {
namespace {

namespace fs = std::filesystem;

const char* kAttrs = R"({"multiscales": [{"version": "0.4",
  "axes": [{"name": "z", "type": "space"}, {"name": "y", "type": "space"},
           {"name": "x", "type": "space"}],
  "datasets": [{"path": "0", "coordinateTransformations": [{"type": "scale", "scale": [1, 1, 1]}]}]}]})";

std::string zarray(const std::string& shape,
                   const std::string& chunks,
                   const std::string& dtype = "<u2",
                   const std::string& compressor = "null",
                   const std::string& extra = "") {
    return R"({"zarr_format": 2, "shape": )" + shape + R"(, "chunks": )" + chunks +
           R"(, "dtype": ")" + dtype + R"(", "order": "C", "filters": null, "fill_value": 0,
 "compressor": )" +
           compressor + extra + "}";
}

fs::path makeImage(const test::TempDir& dir,
                   const std::string& name,
                   const std::string& array,
                   const std::string& attrs = kAttrs) {
    const fs::path image = dir / name;
    omz_test::writeText(image / ".zattrs", attrs);
    omz_test::writeText(image / "0" / ".zarray", array);
    return image;
}

Error openError(const fs::path& image, const io::ReadOptions& options = {}) {
    auto v = io::open(image, options);
    EXPECT_FALSE(v) << image;
    return v ? Error{} : v.error();
}

TEST(OmeZarrBadInput, TruncatedChunk) {
    test::TempDir dir;
    const auto image = makeImage(dir, "t.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]"));
    omz_test::writeText(image / "0" / "0.0.0", std::string(10, 'x'));  // 16 bytes expected
    const Error e = openError(image);
    EXPECT_EQ(e.code, ErrorCode::Truncated);
    EXPECT_NE(e.describe().find("0.0.0"), std::string::npos) << e.describe();
    EXPECT_EQ(e.describe().find('\n'), std::string::npos);
}

TEST(OmeZarrBadInput, TruncatedAndCorruptCompressedChunks) {
    test::TempDir dir;
    VolumeGeometry g;
    g.dims = {40, 30, 20};
    auto v = Volume::create(g, VoxelType::Int16);
    ASSERT_TRUE(v);
    for (std::size_t i = 0; i < v->voxels<std::int16_t>().size(); ++i)
        v->voxels<std::int16_t>()[i] = std::int16_t(i % 1000);
    for (auto c : {io::OmeZarrCompression::BloscZstd, io::OmeZarrCompression::Zlib}) {
        const fs::path out = dir / (std::string(io::toString(c)) + ".ome.zarr");
        io::OmeZarrWriteOptions o;
        o.compression = c;
        ASSERT_TRUE(io::writeOmeZarr(*v, out, o));
        const fs::path chunk = out / "0" / "0" / "0" / "0";
        const auto size = fs::file_size(chunk);
        fs::resize_file(chunk, size / 2);
        Error e = openError(out);
        EXPECT_TRUE(e.code == ErrorCode::Truncated || e.code == ErrorCode::InvalidFormat)
            << e.describe();
        EXPECT_NE(e.describe().find("0/0/0/0"), std::string::npos) << e.describe();
        // Same size, garbage inside.
        omz_test::writeText(chunk, std::string(size, '\x5a'));
        e = openError(out);
        EXPECT_EQ(e.code, ErrorCode::InvalidFormat) << e.describe();
    }
}

TEST(OmeZarrBadInput, UnknownCodecAndFilters) {
    test::TempDir dir;
    Error e = openError(
        makeImage(dir, "a.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]", "<u2", R"({"id": "lz4"})")));
    EXPECT_EQ(e.code, ErrorCode::Unsupported);
    EXPECT_NE(e.message.find("\"lz4\""), std::string::npos) << e.describe();
    EXPECT_NE(e.describe().find(".zarray"), std::string::npos);
    e = openError(makeImage(dir, "b.ome.zarr",
                            R"({"zarr_format": 2, "shape": [2,2,2], "chunks": [2,2,2],
                "dtype": "<u2", "order": "C", "compressor": null,
                "filters": [{"id": "delta", "dtype": "<u2"}], "fill_value": 0})"));
    EXPECT_EQ(e.code, ErrorCode::Unsupported);
    e = openError(makeImage(dir, "c.ome.zarr",
                            zarray("[2, 2, 2]", "[2, 2, 2]", "<u2", "null", R"(, "order": "F")")));
    // The later of two keys wins, as in Python's json: Fortran order, not supported.
    EXPECT_EQ(e.code, ErrorCode::Unsupported);
}

TEST(OmeZarrBadInput, AbsurdShapesAndChunks) {
    test::TempDir dir;
    // 8 PB of voxels: refused by the memory limit, nothing allocated.
    Error e = openError(
        makeImage(dir, "a.ome.zarr", zarray("[1000000, 1000000, 1000000]", "[64, 64, 64]")));
    EXPECT_EQ(e.code, ErrorCode::TooLarge) << e.describe();
    // One chunk of 2 TB.
    e = openError(makeImage(dir, "b.ome.zarr", zarray("[64, 64, 64]", "[10000, 10000, 10000]")));
    EXPECT_EQ(e.code, ErrorCode::TooLarge) << e.describe();
    EXPECT_NE(e.message.find("rechunk"), std::string::npos);
    // Negative, zero and non-integer extents.
    for (const char* shape : {"[-1, 2, 2]", "[0, 2, 2]", "[2.5, 2, 2]", "[]", "\"big\""}) {
        e = openError(makeImage(dir, "c.ome.zarr", zarray(shape, "[2, 2, 2]")));
        EXPECT_EQ(e.code, ErrorCode::InvalidFormat) << shape << ": " << e.describe();
    }
    // Shape and chunks of different rank; a shape that does not match the axes.
    e = openError(makeImage(dir, "d.ome.zarr", zarray("[2, 2, 2]", "[2, 2]")));
    EXPECT_EQ(e.code, ErrorCode::InvalidFormat);
    e = openError(makeImage(dir, "e.ome.zarr", zarray("[2, 2, 2, 2]", "[2, 2, 2, 2]")));
    EXPECT_EQ(e.code, ErrorCode::InvalidFormat);
    // A limit the caller sets (--max-memory) is honoured.
    io::ReadOptions small;
    small.maxBytes = 1000;
    e = openError(makeImage(dir, "f.ome.zarr", zarray("[20, 20, 20]", "[8, 8, 8]")), small);
    EXPECT_EQ(e.code, ErrorCode::TooLarge);
}

TEST(OmeZarrBadInput, DtypeMismatchAndUnsupportedDtypes) {
    test::TempDir dir;
    // The .zarray says f8 but the chunk holds 2-byte samples.
    auto image = makeImage(dir, "a.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]", "<f8"));
    omz_test::writeText(image / "0" / "0.0.0", std::string(16, '\0'));
    Error e = openError(image);
    EXPECT_EQ(e.code, ErrorCode::Truncated);
    EXPECT_NE(e.message.find("expected 64"), std::string::npos) << e.describe();
    // More bytes than the dtype allows.
    image = makeImage(dir, "b.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]", "|u1"));
    omz_test::writeText(image / "0" / "0.0.0", std::string(16, '\0'));
    EXPECT_EQ(openError(image).code, ErrorCode::InvalidFormat);
    for (const char* dtype : {"<c8", "<f2", "|b1", "<U4", "u2"}) {
        e = openError(makeImage(dir, "c.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]", dtype)));
        EXPECT_EQ(e.code, ErrorCode::Unsupported) << dtype << ": " << e.describe();
    }
    e = openError(makeImage(dir, "d.ome.zarr", zarray("[2, 2, 2]", "[2, 2, 2]", "|u2")));
    EXPECT_EQ(e.code, ErrorCode::InvalidFormat);
}

TEST(OmeZarrBadInput, SeparatorsPathsAndFanOut) {
    test::TempDir dir;
    // "/" separator: chunks in nested folders; a flat "0.0.0" is not the chunk (fill value).
    auto image = makeImage(
        dir, "a.ome.zarr",
        zarray("[1, 1, 2]", "[1, 1, 1]", "|u1", "null", R"(, "dimension_separator": "/")"));
    omz_test::writeText(image / "0" / "0" / "0" / "1", "\x07");
    omz_test::writeText(image / "0" / "0.0.0", "\x09");
    auto v = io::open(image);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->value(0, 0, 0), 0);
    EXPECT_EQ(v->value(1, 0, 0), 7);
    // A chunk key that is a folder.
    fs::create_directories(image / "0" / "0" / "0" / "0");
    EXPECT_EQ(openError(image).code, ErrorCode::InvalidFormat);
    // A bad separator.
    EXPECT_EQ(openError(makeImage(dir, "b.ome.zarr",
                                  zarray("[1, 1, 1]", "[1, 1, 1]", "|u1", "null",
                                         R"(, "dimension_separator": "\\")")))
                  .code,
              ErrorCode::InvalidFormat);
    // Fan-out: 1-voxel chunks over 512^3 would be 134 million files to look up.
    Error e =
        openError(makeImage(dir, "c.ome.zarr", zarray("[512, 512, 512]", "[1, 1, 1]", "|u1")));
    EXPECT_EQ(e.code, ErrorCode::TooLarge) << e.describe();
    EXPECT_NE(e.message.find("too many"), std::string::npos);
    // Dataset paths that leave the group.
    for (const char* path : {"../0", "/etc", "0/../../x", "", "a//b"}) {
        std::string attrs = kAttrs;
        attrs.replace(attrs.find("\"path\": \"0\""), 11, std::string("\"path\": \"") + path + "\"");
        e = openError(makeImage(dir, "d.ome.zarr", zarray("[1, 1, 1]", "[1, 1, 1]", "|u1"), attrs));
        EXPECT_EQ(e.code, ErrorCode::InvalidFormat) << path << ": " << e.describe();
    }
}

TEST(OmeZarrBadInput, AxesUnitsAndTransforms) {
    test::TempDir dir;
    const std::string array = zarray("[3, 2, 2, 2]", "[1, 2, 2, 2]", "|u1");
    // A channel axis of size 3: one volume only.
    std::string attrs = R"({"multiscales": [{"version": "0.4",
      "axes": [{"name": "c", "type": "channel"}, {"name": "z", "type": "space"},
               {"name": "y", "type": "space"}, {"name": "x", "type": "space"}],
      "datasets": [{"path": "0"}]}]})";
    Error e = openError(makeImage(dir, "a.ome.zarr", array, attrs));
    EXPECT_EQ(e.code, ErrorCode::Unsupported);
    EXPECT_NE(e.message.find("\"c\" has 3 entries"), std::string::npos) << e.describe();
    // An unknown unit, a zero scale, a transformation type Lucent does not apply.
    const std::string a3 = zarray("[2, 2, 2]", "[2, 2, 2]", "|u1");
    attrs = kAttrs;
    attrs.replace(attrs.find("\"type\": \"space\"}"), 16,
                  "\"type\": \"space\", \"unit\": \"parsnip\"}");
    EXPECT_EQ(openError(makeImage(dir, "b.ome.zarr", a3, attrs)).code, ErrorCode::InvalidFormat);
    attrs = kAttrs;
    attrs.replace(attrs.find("[1, 1, 1]"), 9, "[0, 1, 1]");
    EXPECT_EQ(openError(makeImage(dir, "c.ome.zarr", a3, attrs)).code, ErrorCode::InvalidFormat);
    attrs = kAttrs;
    attrs.replace(attrs.find("\"scale\", \"scale\": [1, 1, 1]"), 27, "\"affine\", \"affine\": [1]");
    EXPECT_EQ(openError(makeImage(dir, "d.ome.zarr", a3, attrs)).code, ErrorCode::Unsupported);
    // Not JSON; no multiscales; no .zattrs at all.
    EXPECT_EQ(openError(makeImage(dir, "e.ome.zarr", a3, "{not json")).code,
              ErrorCode::InvalidFormat);
    EXPECT_EQ(openError(makeImage(dir, "f.ome.zarr", a3, "{}")).code, ErrorCode::InvalidFormat);
    fs::create_directories(dir / "g.ome.zarr");
    EXPECT_EQ(openError(dir / "g.ome.zarr").code, ErrorCode::NotFound);
    // The level's .zarray is missing.
    fs::remove(makeImage(dir, "h.ome.zarr", a3) / "0" / ".zarray");
    EXPECT_EQ(openError(dir / "h.ome.zarr").code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace lucent
