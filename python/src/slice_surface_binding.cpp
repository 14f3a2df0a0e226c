// lucent.slice (an MPR slice or slab as a NumPy array) and lucent.surface (an isosurface as
// vertex and face arrays).
#include <lucent/mpr/plane.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>
#include <lucent/volume/modality_guess.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "bindings.h"

namespace lucent::python {
namespace {

constexpr int kMaxSmoothIterations = 10000;  // the CLI's --smooth bound

mpr::Orientation orientationFrom(const std::string& text) {
    const auto orientation = mpr::orientationFromString(text);
    if (!orientation || *orientation == mpr::Orientation::Oblique)
        throw py::value_error(
            "lucent.slice: plane must be 'axial', 'coronal' or 'sagittal', not '" + text + "'");
    return *orientation;
}

Result<mpr::Plane> planeFor(mpr::Orientation orientation,
                            const VolumeGeometry& geometry,
                            std::optional<double> position,
                            std::optional<double> index,
                            std::optional<double> fraction) {
    if (int(position.has_value()) + int(index.has_value()) + int(fraction.has_value()) > 1)
        return makeError(ErrorCode::InvalidArgument,
                         "lucent.slice: give at most one of position, index and fraction");
    if (position)
        return mpr::planeAtPosition(orientation, geometry, *position);
    if (index)
        return mpr::planeAtIndex(orientation, geometry, *index);
    return mpr::planeAtFraction(orientation, geometry, fraction.value_or(0.5));
}

std::optional<mpr::WindowLevel> windowFor(const Volume& volume, const py::object& window) {
    if (window.is_none())
        return std::nullopt;
    if (py::isinstance<py::str>(window)) {
        const auto name = window.cast<std::string>();
        if (name == "auto") {
            const auto range = volume.range();
            return mpr::defaultWindowLevel(guessModality(volume, range), range);
        }
        const auto preset = mpr::windowPreset(name);
        if (!preset)
            throw py::value_error("lucent.slice: unknown window preset '" + name + "'");
        return preset;
    }
    const auto wl = window.cast<std::pair<double, double>>();
    const mpr::WindowLevel windowLevel{wl.first, wl.second};
    orRaise(mpr::validate(windowLevel));
    return windowLevel;
}

py::array slice(const Volume& volume,
                const std::string& plane,
                std::optional<double> position,
                std::optional<double> index,
                std::optional<double> fraction,
                double thickness,
                const std::string& slabMode,
                const std::string& interpolation,
                double pixelSpacing,
                const py::object& window,
                int threads) {
    const auto orientation = orientationFrom(plane);
    mpr::ResliceOptions options;
    const auto slab = mpr::slabModeFromString(slabMode);
    const auto filter = mpr::sliceInterpolationFromString(interpolation);
    if (!slab)
        throw py::value_error("lucent.slice: slab_mode must be 'mip', 'minip' or 'mean'");
    if (!filter)
        throw py::value_error("lucent.slice: interpolation must be 'nearest', 'linear' or 'cubic'");
    options.slabMode = *slab;
    options.interpolation = *filter;
    options.slabThicknessMm = thickness;
    options.pixelSpacingMm = pixelSpacing;
    options.threads = checkedThreads(threads, "lucent.slice");
    const auto windowLevel = windowFor(volume, window);

    Result<mpr::SliceImage> image = [&]() -> Result<mpr::SliceImage> {
        const py::gil_scoped_release release;
        LUCENT_ASSIGN_OR_RETURN(
            const auto p, planeFor(orientation, volume.geometry(), position, index, fraction));
        return mpr::reslice(volume, p, options);
    }();
    const auto sliced = orRaise(std::move(image));
    if (windowLevel) {
        const auto grey = mpr::windowImage(sliced, *windowLevel);
        py::array_t<std::uint8_t> out({sliced.height, sliced.width});
        std::copy(grey.begin(), grey.end(), out.mutable_data());
        return out;
    }
    py::array_t<float> out({sliced.height, sliced.width});
    float* values = out.mutable_data();
    for (std::size_t i = 0; i < sliced.values.size(); ++i)
        values[i] = sliced.mask[i] ? sliced.values[i] : std::numeric_limits<float>::quiet_NaN();
    return out;
}

py::tuple surface(
    const Volume& volume, double iso, int smooth, double decimate, bool largest, int threads) {
    if (!std::isfinite(iso))
        throw py::value_error("lucent.surface: iso must be finite");
    checkedThreads(threads, "lucent.surface");
    if (smooth < 0 || smooth > kMaxSmoothIterations)
        throw py::value_error("lucent.surface: smooth must be 0..10000 iterations");
    if (!(decimate > 0 && decimate <= 1))
        throw py::value_error("lucent.surface: decimate must be in (0, 1]");
    Result<surface::Mesh> extracted = [&]() -> Result<surface::Mesh> {
        const py::gil_scoped_release release;
        surface::IsosurfaceOptions options;
        options.iso = iso;
        options.threads = threads;
        LUCENT_ASSIGN_OR_RETURN(auto mesh, surface::extractIsosurface(volume, options));
        if (largest)
            surface::keepLargestComponent(mesh);
        if (smooth > 0)
            LUCENT_TRY(surface::smoothTaubin(mesh, {.iterations = smooth}));
        if (decimate < 1)
            LUCENT_TRY(surface::decimate(mesh, decimate));
        return mesh;
    }();
    const auto mesh = orRaise(std::move(extracted));
    const auto n = py::ssize_t(mesh.positions.size());
    const auto m = py::ssize_t(mesh.triangleCount());
    py::array_t<float> vertices({n, py::ssize_t(3)});
    py::array_t<std::int32_t> faces({m, py::ssize_t(3)});
    float* v = vertices.mutable_data();
    for (const auto& p : mesh.positions) {
        *v++ = p.x;
        *v++ = p.y;
        *v++ = p.z;
    }
    std::int32_t* f = faces.mutable_data();
    for (const std::uint32_t i : mesh.indices) *f++ = std::int32_t(i);
    return py::make_tuple(vertices, faces);
}

}  // namespace

void bindSliceAndSurface(py::module_& module) {
    module.def(
        "slice", &slice, py::arg("volume"), py::arg("plane") = "axial",
        py::arg("position") = py::none(), py::arg("index") = py::none(),
        py::arg("fraction") = py::none(), py::arg("thickness") = 0.0, py::arg("slab_mode") = "mip",
        py::arg("interpolation") = "linear", py::arg("pixel_spacing") = 0.0,
        py::arg("window") = py::none(), py::arg("threads") = 0,
        R"(An axial, coronal or sagittal slice in radiological orientation (rows top to bottom).

Where: position (mm along the plane's axis), index (voxel) or fraction (0..1, default 0.5).
thickness (mm) > 0 makes a slab (slab_mode 'mip', 'minip' or 'mean'). Returns float32 physical
values, NaN outside the volume; with window=(width, level), a preset name ('brain', 'bone',
...) or 'auto', the windowed uint8 image instead.)");
    module.def(
        "surface", &surface, py::arg("volume"), py::arg("iso"), py::arg("smooth") = 0,
        py::arg("decimate") = 1.0, py::arg("largest") = false, py::arg("threads") = 0,
        R"(The isosurface where the volume crosses iso (HU for CT), as `lucent surface` makes it.

Returns (vertices, faces): (n, 3) float32 LPS mm and (m, 3) int32 indices, counter-clockwise
seen from outside. smooth: Taubin iterations; decimate: fraction of triangles kept; largest:
keep the largest connected piece only.)");
}

}  // namespace lucent::python
