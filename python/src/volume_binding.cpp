// lucent.Volume (a NumPy view of the voxels, geometry in LPS mm), lucent.open and lucent.write.
#include <lucent/io/open.h>
#include <lucent/io/read_options.h>
#include <lucent/volume/modality_guess.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.h"

namespace lucent::python {
namespace {

using Triple = std::array<double, 3>;
using Matrix3 = std::array<std::array<double, 3>, 3>;

Vec3d toVec(const Triple& t) {
    return {t[0], t[1], t[2]};
}
// Python tuples (pybind11 turns std::array into a list).
std::tuple<double, double, double> toTuple(const Vec3d& v) {
    return {v.x, v.y, v.z};
}

py::dtype dtypeOf(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8:
            return py::dtype::of<std::uint8_t>();
        case VoxelType::Int16:
            return py::dtype::of<std::int16_t>();
        case VoxelType::UInt16:
            return py::dtype::of<std::uint16_t>();
        case VoxelType::Float32:
            return py::dtype::of<float>();
    }
    return py::dtype::of<float>();
}

std::optional<VoxelType> voxelTypeOf(const py::dtype& dtype) {
    for (VoxelType type :
         {VoxelType::UInt8, VoxelType::Int16, VoxelType::UInt16, VoxelType::Float32})
        if (dtype.is(dtypeOf(type)) || dtype.equal(dtypeOf(type)))
            return type;
    return std::nullopt;
}

// Volume(array, spacing, origin, direction, modality): the array is (z, y, x), x fastest; its
// values are copied into the volume (whose .array is then a view of them).
std::shared_ptr<Volume> volumeFromArray(py::array array,
                                        const Triple& spacing,
                                        const Triple& origin,
                                        const Matrix3& direction,
                                        const std::string& modality) {
    if (!array.dtype().attr("isnative").cast<bool>())  // e.g. big-endian '>i2': to native order
        array = array.attr("astype")(array.dtype().attr("newbyteorder")("="));
    const auto type = voxelTypeOf(array.dtype());
    if (!type)
        throw py::type_error("lucent.Volume: dtype " + std::string(py::str(array.dtype())) +
                             " is not a voxel type Lucent stores (uint8, int16, uint16, "
                             "float32); convert with array.astype(numpy.float32)");
    if (array.ndim() != 3)
        throw py::value_error("lucent.Volume: the array must have 3 dimensions (z, y, x), not " +
                              std::to_string(array.ndim()));
    VolumeGeometry geometry;
    geometry.dims = {array.shape(2), array.shape(1), array.shape(0)};
    geometry.spacingMm = toVec(spacing);
    geometry.originMm = toVec(origin);
    geometry.direction.m = direction;
    auto volume = orRaise(Volume::create(geometry, *type));
    volume.info().modality = modality;
    volume.info().sourceFormat = "numpy";
    // A C-contiguous copy (a no-op for a contiguous array) so one memcpy fills the volume.
    const auto contiguous = py::array::ensure(array, py::array::c_style | py::array::forcecast);
    std::memcpy(volume.bytes().data(), contiguous.data(), volume.bytes().size());
    return std::make_shared<Volume>(std::move(volume));
}

py::array arrayView(py::object self) {
    auto& volume = self.cast<Volume&>();
    const auto& dims = volume.dims();
    const auto bytes = py::ssize_t(bytesPerVoxel(volume.type()));
    const std::vector<py::ssize_t> shape{dims.z, dims.y, dims.x};
    const std::vector<py::ssize_t> strides{bytes * dims.x * dims.y, bytes * dims.x, bytes};
    return py::array(dtypeOf(volume.type()), shape, strides, volume.bytes().data(), self);
}

py::array matrixArray(const Mat3& m, const Vec3d* translation) {
    const int n = translation ? 4 : 3;
    py::array_t<double> out({n, n});
    auto a = out.mutable_unchecked<2>();
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) a(r, c) = r < 3 && c < 3 ? m.m[r][c] : (r == c ? 1.0 : 0.0);
    if (translation)
        for (int r = 0; r < 3; ++r) a(r, 3) = (*translation)[r];
    return out;
}

// open()'s keyword arguments, named as the CLI's flags are (--raw-dims -> raw_dims).
void applyReadOption(io::ReadOptions& options, const std::string& name, const py::handle& value) {
    if (name == "spacing")
        options.spacingMm = toVec(value.cast<Triple>());
    else if (name == "series")
        options.seriesUid = value.cast<std::string>();
    else if (name == "single_file")
        options.singleFile = value.cast<bool>();
    else if (name == "refuse_uneven")
        options.unevenSlices =
            value.cast<bool>() ? io::UnevenSlicePolicy::Refuse : io::UnevenSlicePolicy::Resample;
    else if (name == "stack_orientation")
        options.stackOrientation = value.cast<std::string>();
    else if (name == "flip_slices")
        options.flipSlices = value.cast<bool>();
    else if (name == "raw_dims") {
        const auto d = value.cast<std::array<int, 3>>();
        options.rawDims = Vec3i{d[0], d[1], d[2]};
    } else if (name == "raw_type") {
        const auto text = value.cast<std::string>();
        options.rawType = voxelTypeFromString(text);
        if (!options.rawType)
            throw py::value_error(
                "lucent.open: raw_type must be uint8, int16, uint16 or "
                "float32, not '" +
                text + "'");
    } else if (name == "endian") {
        const auto text = value.cast<std::string>();
        if (text != "little" && text != "big")
            throw py::value_error("lucent.open: endian must be 'little' or 'big'");
        options.rawEndian = text == "big" ? io::Endian::Big : io::Endian::Little;
    } else if (name == "raw_header")
        options.rawHeaderBytes = value.cast<std::uint64_t>();
    else if (name == "allow_external_data")
        options.allowExternalData = value.cast<bool>();
    else if (name == "level")
        options.omeZarrLevel = value.cast<int>();
    else if (name == "max_memory") {
        const double mib = value.cast<double>();
        if (!(mib > 0 && mib <= 1024.0 * 1024 * 1024))
            throw py::value_error(
                "lucent.open: max_memory must be above 0 and at most "
                "1 PiB (in MiB)");
        options.maxBytes = std::uint64_t(mib * 1024 * 1024);
    } else if (name == "threads")
        options.threads = checkedThreads(value.cast<int>(), "lucent.open");
    else
        throw py::type_error("lucent.open: unknown option '" + name +
                             "' (spacing, series, single_file, refuse_uneven, "
                             "stack_orientation, flip_slices, raw_dims, raw_type, endian, "
                             "raw_header, allow_external_data, level, max_memory, threads)");
}

io::ReadOptions readOptionsFrom(const py::kwargs& kwargs) {
    io::ReadOptions options;
    forEachOption("lucent.open", kwargs, [&](const std::string& name, const py::handle& value) {
        applyReadOption(options, name, value);
    });
    return options;
}

std::shared_ptr<Volume> openVolume(const std::filesystem::path& path, const py::kwargs& kwargs) {
    auto options = readOptionsFrom(kwargs);
    std::vector<std::string> warnings;
    options.warn = [&warnings](const std::string& message) { warnings.push_back(message); };
    Result<Volume> volume = [&] {
        const py::gil_scoped_release release;
        return io::open(path, options);
    }();
    const auto warn = py::module_::import("warnings").attr("warn");
    for (const auto& message : warnings) warn(message);
    return std::make_shared<Volume>(orRaise(std::move(volume)));
}

}  // namespace

void bindVolume(py::module_& module) {
    py::class_<Volume, std::shared_ptr<Volume>>(module, "Volume", R"(A 3D image in LPS millimetres.

Voxel (i, j, k) sits at world_from_index @ (i, j, k, 1); values are physical (HU for CT).
Volume(array, spacing, origin, direction, modality) copies a (z, y, x) NumPy array of uint8,
int16, uint16 or float32.)")
        .def(py::init(&volumeFromArray), py::arg("array"), py::arg("spacing") = Triple{1, 1, 1},
             py::arg("origin") = Triple{0, 0, 0},
             py::arg("direction") = Matrix3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
             py::arg("modality") = "")
        .def_property_readonly("array", &arrayView,
                               "The voxels as a writable (z, y, x) NumPy view, x fastest: no "
                               "copy, so writes are seen by the next render.")
        .def_property_readonly(
            "dims",
            [](const Volume& v) {
                const auto& d = v.dims();
                return std::tuple<std::int64_t, std::int64_t, std::int64_t>{d.x, d.y, d.z};
            },
            "Voxel counts (x, y, z).")
        .def_property_readonly(
            "spacing", [](const Volume& v) { return toTuple(v.spacingMm()); },
            "Voxel spacing (x, y, z) in mm.")
        .def_property_readonly(
            "origin", [](const Volume& v) { return toTuple(v.originMm()); },
            "World position (LPS mm) of voxel (0, 0, 0).")
        .def_property_readonly(
            "direction", [](const Volume& v) { return matrixArray(v.direction(), nullptr); },
            "3x3 matrix whose columns are the i, j, k axes in LPS.")
        .def_property_readonly(
            "world_from_index",
            [](const Volume& v) {
                const auto affine = v.worldFromIndex();
                return matrixArray(affine.linear, &affine.translation);
            },
            "4x4 matrix from voxel index (i, j, k, 1) to LPS mm.")
        .def_property_readonly(
            "modality", [](const Volume& v) { return guessModality(v).modality; },
            "'CT', 'MR', 'US', or '' (the reader's tag, else Lucent's guess).")
        .def_property_readonly("dtype", [](const Volume& v) { return dtypeOf(v.type()); })
        .def_property_readonly(
            "range",
            [](const Volume& v) {
                const auto r = v.range();
                return std::pair<double, double>{r.min, r.max};
            },
            "(min, max) over the finite voxels.")
        .def("__repr__", [](const Volume& v) {
            const auto& d = v.dims();
            const auto& s = v.spacingMm();
            return "<lucent.Volume " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
                   std::to_string(d.z) + " " + toString(v.type()) + ", spacing " +
                   std::string(py::str(py::make_tuple(s.x, s.y, s.z))) + " mm>";
        });

    module.def("open", &openVolume, py::arg("path"),
               R"(Reads a DICOM folder or file, NIfTI, NRRD, MetaImage, OME-Zarr, raw file or image
stack. Keyword options are the CLI's reader flags: spacing=(x, y, z), series=UID,
single_file, refuse_uneven, stack_orientation, flip_slices, raw_dims=(x, y, z), raw_type,
endian, raw_header, allow_external_data, level (OME-Zarr), max_memory (MiB), threads.
Reader warnings are issued as Python warnings; errors raise lucent.Error.)");
    module.def(
        "write",
        [](const Volume& volume, const std::filesystem::path& path) {
            Result<void> written = [&] {
                const py::gil_scoped_release release;
                return io::writeVolume(volume, path);
            }();
            orRaise(std::move(written));
        },
        py::arg("volume"), py::arg("path"),
        "Writes .nii/.nii.gz/.nrrd/.mha/.mhd/.ome.zarr (by extension), atomically.");
}

}  // namespace lucent::python
