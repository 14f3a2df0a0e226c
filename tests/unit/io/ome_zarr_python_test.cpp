// OME-Zarr against another implementation, Debian's python3-zarr: files Python's zarr writes
// (zlib and blosc chunks, both separators, a missing chunk, big-endian floats, a channel axis
// of size 1, micrometre and centimetre units) read with the right values and geometry, and
// pyramids Lucent writes read by Python's zarr with identical values and NGFF 0.4 metadata.
#include <lucent/io/ome_zarr.h>
#include <lucent/io/open.h>
#include <support/test_support.h>

#include <cmath>

#include "ome_zarr_test_util.h"

namespace lucent {
namespace {

namespace fs = std::filesystem;

const char* kWriteScript = R"PY(
import os, sys, json
import numpy as np, zarr, numcodecs
out, which = sys.argv[1], sys.argv[2]
z, y, x = np.meshgrid(np.arange(5), np.arange(6), np.arange(7), indexing='ij')
value = (x + 10 * y + 100 * z)
store = zarr.DirectoryStore(out)
root = zarr.group(store=store, overwrite=True)
if which == 'zlib':
    a = root.create_dataset('0', shape=(5, 6, 7), chunks=(2, 3, 4), dtype='<i2',
                            compressor=numcodecs.Zlib(level=5), fill_value=-7,
                            dimension_separator='/')
    a[:] = value.astype('<i2')
    os.remove(os.path.join(out, '0', '1', '1', '0'))  # chunk z 2..3, y 3..5, x 0..3
    axes = [{'name': n, 'type': 'space', 'unit': 'micrometer'} for n in 'zyx']
    datasets = [{'path': '0', 'coordinateTransformations': [
        {'type': 'scale', 'scale': [2000.0, 500.0, 250.0]},
        {'type': 'translation', 'translation': [-3000.0, 1500.0, 10000.0]}]}]
else:
    for level, shape in ((0, (1, 10, 12, 14)), (1, (1, 5, 6, 7))):
        a = root.create_dataset(str(level), shape=shape, chunks=(1, 4, 4, 4), dtype='>f4',
                                compressor=numcodecs.Blosc(cname='zstd', clevel=3,
                                                           shuffle=numcodecs.Blosc.SHUFFLE),
                                fill_value=0.0)
        if level == 1:
            a[0] = (value * 0.25).astype('>f4')
    axes = [{'name': 'c', 'type': 'channel'}] + [
        {'name': n, 'type': 'space', 'unit': 'centimeter'} for n in 'zyx']
    datasets = [{'path': str(l), 'coordinateTransformations': [
        {'type': 'scale', 'scale': [1.0, 0.1 * 2 ** l, 0.2 * 2 ** l, 0.3 * 2 ** l]}]}
        for l in (0, 1)]
root.attrs['multiscales'] = [{'version': '0.4', 'axes': axes, 'datasets': datasets,
                              'coordinateTransformations': [
                                  {'type': 'translation', 'translation': [0, 1, 2, 3]}]
                              if which != 'zlib' else [{'type': 'scale', 'scale': [1, 1, 1]}]}]
)PY";

TEST(OmeZarrPython, ReadsZlibWithMissingChunkAndUnits) {
    LUCENT_REQUIRE_ZARR_PYTHON(py);
    test::TempDir dir;
    const fs::path image = dir / "zlib.ome.zarr";
    ASSERT_EQ(omz_test::runPython(py, dir.path(), kWriteScript, "'" + image.string() + "' zlib"),
              0);
    ASSERT_EQ(io::detectFormat(image).value(), io::Format::OmeZarr);
    auto v = io::open(image);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->type(), VoxelType::Int16);
    EXPECT_EQ(v->dims(), (Vec3i{7, 6, 5}));
    EXPECT_NEAR(v->spacingMm().x, 0.25, 1e-12);
    EXPECT_NEAR(v->spacingMm().y, 0.5, 1e-12);
    EXPECT_NEAR(v->spacingMm().z, 2.0, 1e-12);
    EXPECT_NEAR(v->originMm().x, 10.0, 1e-12);
    EXPECT_NEAR(v->originMm().y, 1.5, 1e-12);
    EXPECT_NEAR(v->originMm().z, -3.0, 1e-12);
    EXPECT_EQ(v->direction(), Mat3::identity());
    for (int z = 0; z < 5; ++z)
        for (int y = 0; y < 6; ++y)
            for (int x = 0; x < 7; ++x) {
                const bool missing = z >= 2 && z < 4 && y >= 3 && x < 4;
                EXPECT_EQ(v->value(x, y, z), missing ? -7.0 : x + 10 * y + 100 * z)
                    << x << "," << y << "," << z;
            }
}

TEST(OmeZarrPython, ReadsBloscBigEndianLevelWithChannelAxis) {
    LUCENT_REQUIRE_ZARR_PYTHON(py);
    test::TempDir dir;
    const fs::path image = dir / "blosc.zarr";  // found by its .zattrs, not its name
    ASSERT_EQ(omz_test::runPython(py, dir.path(), kWriteScript, "'" + image.string() + "' blosc"),
              0);
    io::ReadOptions options;
    options.omeZarrLevel = 1;
    auto v = io::open(image, options);
    ASSERT_TRUE(v) << v.error().describe();
    EXPECT_EQ(v->type(), VoxelType::Float32);
    EXPECT_EQ(v->dims(), (Vec3i{7, 6, 5}));
    EXPECT_NEAR(v->spacingMm().x, 6.0, 1e-9);  // 0.3 cm * 2
    EXPECT_NEAR(v->spacingMm().y, 4.0, 1e-9);
    EXPECT_NEAR(v->spacingMm().z, 2.0, 1e-9);
    EXPECT_NEAR(v->originMm().x, 30.0, 1e-9);
    EXPECT_NEAR(v->originMm().y, 20.0, 1e-9);
    EXPECT_NEAR(v->originMm().z, 10.0, 1e-9);
    for (int z = 0; z < 5; ++z)
        for (int y = 0; y < 6; ++y)
            for (int x = 0; x < 7; ++x) ASSERT_EQ(v->value(x, y, z), 0.25 * (x + 10 * y + 100 * z));
    // Level 0 holds no chunk at all: every voxel is the fill value.
    auto level0 = io::open(image);
    ASSERT_TRUE(level0) << level0.error().describe();
    EXPECT_EQ(level0->dims(), (Vec3i{14, 12, 10}));
    EXPECT_EQ(level0->range().max, 0.0);
    options.omeZarrLevel = 2;
    auto none = io::open(image, options);
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().message.find("levels, 0 to 1"), std::string::npos);
}

const char* kCheckScript = R"PY(
import sys, json
import numpy as np, zarr
path, raw, dims = sys.argv[1], sys.argv[2], [int(v) for v in sys.argv[3].split(',')]
root = zarr.open_group(path, mode='r')
ms = root.attrs['multiscales']
assert isinstance(ms, list) and len(ms) == 1, ms
m = ms[0]
assert m['version'] == '0.4'
axes = m['axes']
assert [a['name'] for a in axes] == ['z', 'y', 'x'], axes
assert all(a['type'] == 'space' and a['unit'] == 'millimeter' for a in axes), axes
ds = m['datasets']
assert len(ds) >= 2, ds
shape = tuple(reversed(dims))
prev = None
for i, d in enumerate(ds):
    ct = d['coordinateTransformations']
    assert [t['type'] for t in ct] == ['scale', 'translation'], ct
    assert len(ct[0]['scale']) == 3 and len(ct[1]['translation']) == 3
    a = root[d['path']]
    assert a.ndim == 3 and a.dtype == np.dtype('<i2'), (a.ndim, a.dtype)
    assert a.shape == shape, (a.shape, shape)
    if prev is not None:
        assert ct[0]['scale'] == [2 * s for s in prev], (ct, prev)
    prev = ct[0]['scale']
    shape = tuple((s + 1) // 2 for s in shape)
level0 = root[ds[0]['path']][:]
assert level0.tobytes() == open(raw, 'rb').read(), 'level 0 differs'
level1 = root[ds[1]['path']][:]
expect = level0[0:2, 0:2, 0:2].astype(float).mean()
assert abs(level1[0, 0, 0] - expect) <= 0.5, (level1[0, 0, 0], expect)
print('python zarr: ok')
)PY";

TEST(OmeZarrPython, PythonReadsLucentPyramid) {
    LUCENT_REQUIRE_ZARR_PYTHON(py);
    test::TempDir dir;
    VolumeGeometry g;
    g.dims = {150, 70, 45};
    g.spacingMm = {0.5, 0.75, 2.5};
    g.originMm = {-10, 20.25, 300};
    auto v = Volume::create(g, VoxelType::Int16);
    ASSERT_TRUE(v);
    auto voxels = v->voxels<std::int16_t>();
    for (std::size_t i = 0; i < voxels.size(); ++i)
        voxels[i] = std::int16_t(int(i % 997) * 7 - 3000);
    for (auto c : {io::OmeZarrCompression::BloscZstd, io::OmeZarrCompression::Zlib,
                   io::OmeZarrCompression::None}) {
        const fs::path out = dir / (std::string(io::toString(c)) + ".ome.zarr");
        io::OmeZarrWriteOptions options;
        options.compression = c;
        ASSERT_TRUE(io::writeOmeZarr(*v, out, options));
        const fs::path raw = dir / "level0.raw";
        {
            std::ofstream f(raw, std::ios::binary);
            f.write(reinterpret_cast<const char*>(v->bytes().data()),
                    std::streamsize(v->bytes().size()));
        }
        EXPECT_EQ(omz_test::runPython(py, dir.path(), kCheckScript,
                                      "'" + out.string() + "' '" + raw.string() + "' 150,70,45"),
                  0)
            << io::toString(c);
    }
}

}  // namespace
}  // namespace lucent
