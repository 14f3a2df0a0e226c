// lucent.render: the same options and defaults as `lucent render` (render::RenderOptions, and
// cinematic::CinematicSettings for mode='cinematic'), returning the image as an (h, w, 4) uint8
// NumPy array (sRGB, straight alpha).
#include <lucent/cinematic/cinematic.h>
#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/transfer/appearance.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "bindings.h"

namespace lucent::python {
namespace {

constexpr int kMaxImageSide = 16384;  // the CLI's --size bound

std::string jsonText(const py::handle& object) {
    return py::module_::import("json").attr("dumps")(object).cast<std::string>();
}

double finite(const py::handle& value, const char* name) {
    const double x = value.cast<double>();
    if (!std::isfinite(x))
        throw py::value_error(std::string("lucent.render: ") + name + " must be finite");
    return x;
}

void applyAppearance(render::RenderOptions& options, const py::handle& tf) {
    if (py::isinstance<py::dict>(tf))
        options.appearance = orRaise(transfer::appearanceFromJson(jsonText(tf), "tf dict"));
    else
        options.tfPath = tf.cast<std::string>();
}

// The path tracer's options; false when `name` is not one of them.
bool applyCinematicOption(cinematic::CinematicSettings& s,
                          const std::string& name,
                          const py::handle& value) {
    if (name == "spp")
        s.samplesPerPixel = value.cast<int>();
    else if (name == "bounces")
        s.bounces = value.cast<int>();
    else if (name == "seed") {
        const auto seed = value.cast<long long>();
        if (seed < 0 || seed > 4294967295LL)
            throw py::value_error("lucent.render: seed must be 0..4294967295");
        s.seed = std::uint32_t(seed);
    } else if (name == "time_budget")
        s.timeBudgetSeconds = finite(value, "time_budget");
    else if (name == "exposure")
        s.exposure = finite(value, "exposure");
    else if (name == "anisotropy")
        s.anisotropy = finite(value, "anisotropy");
    else if (name == "density_scale")
        s.densityScale = finite(value, "density_scale");
    else if (name == "filter_noise")
        s.filterNoise = value.cast<bool>();
    else
        return false;
    return true;
}

void applyOption(render::RenderOptions& options, const std::string& name, const py::handle& value) {
    if (name == "preset")
        options.preset = value.cast<std::string>();
    else if (name == "tf")
        applyAppearance(options, value);
    else if (name == "mode") {
        const auto text = value.cast<std::string>();
        options.mode = render::renderModeFromString(text);
        if (!options.mode)
            throw py::value_error("lucent.render: unknown mode '" + text +
                                  "' (composite, mip, minip, average, isosurface)");
    } else if (name == "view") {
        const auto text = value.cast<std::string>();
        const auto view = render::standardViewFromString(text);
        if (!view)
            throw py::value_error("lucent.render: unknown view '" + text +
                                  "' (anterior, posterior, left, right, superior, inferior)");
        options.view = *view;
    } else if (name == "size") {
        const auto size = value.cast<std::array<int, 2>>();
        if (size[0] < 1 || size[1] < 1 || size[0] > kMaxImageSide || size[1] > kMaxImageSide)
            throw py::value_error("lucent.render: size must be (width, height), 1..16384 each");
        options.width = size[0];
        options.height = size[1];
    } else if (name == "iso")
        options.isoValues = py::isinstance<py::sequence>(value)
                                ? value.cast<std::vector<double>>()
                                : std::vector<double>{value.cast<double>()};
    else if (name == "azimuth")
        options.azimuthDeg = finite(value, "azimuth");
    else if (name == "elevation")
        options.elevationDeg = finite(value, "elevation");
    else if (name == "roll")
        options.rollDeg = finite(value, "roll");
    else if (name == "zoom")
        options.zoom = finite(value, "zoom");
    else if (name == "dolly")
        options.dolly = finite(value, "dolly");
    else if (name == "parallel")
        options.parallel = value.cast<bool>();
    else if (name == "view_angle")
        options.viewAngleDeg = finite(value, "view_angle");
    else if (name == "sample_distance")
        options.sampleDistanceMm = finite(value, "sample_distance");
    else if (name == "nearest")
        options.interpolation =
            value.cast<bool>() ? Interpolation::Nearest : Interpolation::Trilinear;
    else if (name == "jitter")
        options.jitter = value.cast<bool>();
    else if (name == "reference")
        options.reference = value.cast<bool>();
    else if (name == "shade")
        options.noShade = !value.cast<bool>();
    else if (name == "ambient")
        options.ambient = finite(value, "ambient");
    else if (name == "diffuse")
        options.diffuse = finite(value, "diffuse");
    else if (name == "specular")
        options.specular = finite(value, "specular");
    else if (name == "specular_power")
        options.specularPower = finite(value, "specular_power");
    else if (name == "gradient_smoothing")
        options.gradientSmoothingMm = finite(value, "gradient_smoothing");
    else if (name == "shift_hu")
        options.shiftHu = finite(value, "shift_hu");
    else if (name == "crop") {
        const auto c = value.cast<std::array<int, 6>>();
        options.crop = render::CropBox{{c[0], c[2], c[4]}, {c[1], c[3], c[5]}};
    } else if (name == "planes")
        options.planes = value.cast<bool>();
    else if (name == "background") {
        const auto b = value.cast<std::array<double, 3>>();
        for (const double c : b)
            if (!(c >= 0 && c <= 1))
                throw py::value_error("lucent.render: background must be (r, g, b) in 0..1");
        options.background = b;
    } else if (name == "transparent")
        options.transparent = value.cast<bool>();
    else if (name == "threads")
        options.threads = checkedThreads(value.cast<int>(), "lucent.render");
    else
        throw py::type_error(
            "lucent.render: unknown option '" + name +
            "' (preset, tf, mode, view, size, iso, azimuth, elevation, roll, zoom, dolly, "
            "parallel, view_angle, sample_distance, nearest, jitter, reference, shade, ambient, "
            "diffuse, specular, specular_power, gradient_smoothing, shift_hu, crop, planes, "
            "background, transparent, threads, scene; with mode='cinematic' also spp, bounces, "
            "seed, time_budget, exposure, anisotropy, density_scale, filter_noise)");
}

py::array render(std::shared_ptr<const Volume> volume, const py::kwargs& kwargs) {
    render::RenderOptions options;
    std::optional<cinematic::CinematicSettings> cinematic;
    if (kwargs.contains("scene")) {
        // A scene file's rendering (its input and layers are the caller's: the volume given).
        const py::handle scene = kwargs["scene"];
        const std::string text = py::isinstance<py::dict>(scene) ? jsonText(scene)
                                                                 : py::module_::import("pathlib")
                                                                       .attr("Path")(scene)
                                                                       .attr("read_text")()
                                                                       .cast<std::string>();
        auto file = orRaise(scene::sceneFromJson(text, "scene"));
        options = file.render;
        if (file.cinematic) {
            if (!file.cinematic->environmentFile.empty()) {
                throw py::value_error(
                    "lucent.render: the scene's environment image is read by `lucent render "
                    "--scene`, not here");
            }
            cinematic = file.cinematic->settings;
        }
    }
    if (kwargs.contains("mode")) {
        const bool wanted = kwargs["mode"].cast<std::string>() == "cinematic";
        if (wanted && !cinematic)
            cinematic.emplace();
        if (!wanted)
            cinematic.reset();
    }
    forEachOption("lucent.render", kwargs, [&](const std::string& name, const py::handle& value) {
        if (name == "scene" || (name == "mode" && cinematic))
            return;
        if (cinematic && applyCinematicOption(*cinematic, name, value))
            return;
        applyOption(options, name, value);
    });
    if (cinematic)
        options.mode = render::RenderMode::Composite;  // how the path tracer classifies

    Result<render::Image> result = [&]() -> Result<render::Image> {
        const py::gil_scoped_release release;
        LUCENT_ASSIGN_OR_RETURN(const auto setup, render::buildScene(std::move(volume), options));
        if (cinematic) {
            LUCENT_ASSIGN_OR_RETURN(
                auto traced, cinematic::renderCinematic(setup.scene, setup.params, *cinematic));
            return std::move(traced.image);
        }
        LUCENT_ASSIGN_OR_RETURN(auto rendered, render::renderImage(setup.scene, setup.params));
        return std::move(rendered.image);
    }();
    const auto image = orRaise(std::move(result));
    py::array_t<std::uint8_t> out({image.height, image.width, 4});
    std::copy(image.rgba.begin(), image.rgba.end(), out.mutable_data());
    return out;
}

}  // namespace

void bindRender(py::module_& module) {
    module.def(
        "render", &render, py::arg("volume"),
        R"(Renders the volume; returns an (height, width, 4) uint8 array (sRGB, straight alpha).

Options and defaults are `lucent render`'s: preset (default: chosen for the modality),
tf (an appearance JSON path or dict), mode ('composite', 'mip', 'minip', 'average',
'isosurface', 'cinematic'), view ('anterior', ...), size=(w, h) (512, 512), iso (value or list),
azimuth, elevation, roll (degrees), zoom, dolly, parallel, view_angle, sample_distance (mm),
nearest, jitter, reference, shade, ambient, diffuse, specular, specular_power,
gradient_smoothing (mm), shift_hu, crop=(x0, x1, y0, y1, z0, z1) voxel indices, planes,
background=(r, g, b) 0..1, transparent, threads, and scene (a scene file's path or dict, as
`lucent render --scene`; the other options apply on top of it). mode='cinematic' path
traces the volume and takes spp (16), bounces (3), seed (0), time_budget (s, 0 = none),
exposure (1.5), anisotropy (0), density_scale (1) and filter_noise (False) as well.)");
}

}  // namespace lucent::python
