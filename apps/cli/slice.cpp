// `lucent slice INPUT -o OUT.(png|mha|nrrd)`: multiplanar reformatting (axial, coronal,
// sagittal, oblique), thick slabs, straightened curved reformation, window/level and
// orientation labels. Everything is checked before anything is written.
#include <lucent/core/text_file.h>
#include <lucent/io/open.h>
#include <lucent/io/png_writer.h>
#include <lucent/mpr/labels.h>
#include <lucent/render/render_options.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "curve_file.h"
#include "render_flags.h"
#include "slice_layers.h"
#include "slice_options.h"

namespace lucent::cli {

namespace {

struct SliceCommand {
    SliceCliOptions slice;
    std::string output;
    std::string invert = "auto";  // auto|on|off: the PNG's grey ramp
    SliceLayers layers;
};

// auto follows the volume's display flag (DICOM MONOCHROME1: lowest value white).
bool resolveInvert(const std::string& invert, const Volume& volume) {
    return invert == "auto" ? volume.info().displayInverted : invert == "on";
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

Error withPath(Error e, const std::string& path) {
    if (e.path.empty())
        e.path = path;
    return e;
}
template <class T>
Result<T> withPath(Result<T> r, const std::string& path) {
    if (!r)
        return withPath(std::move(r).error(), path);
    return r;
}

// The slice as a one-voxel-thick float32 volume carrying its world geometry.
Result<Volume> sliceAsVolume(const mpr::SliceImage& image, double thicknessMm) {
    VolumeGeometry g;
    g.dims = {image.width, image.height, 1};
    const double ps = image.geometry.pixelSpacingMm;
    g.spacingMm = {ps, ps, thicknessMm > 0 ? thicknessMm : ps};
    g.originMm = image.geometry.originMm;
    g.direction = Mat3::fromColumns(image.geometry.u, image.geometry.v, image.geometry.normal);
    LUCENT_ASSIGN_OR_RETURN(Volume volume, Volume::create(g, VoxelType::Float32));
    std::copy(image.values.begin(), image.values.end(), volume.voxels<float>().begin());
    volume.info().sourceFormat = "mpr";
    return volume;
}

int runSliceCommand(const SliceCommand& c) {
    const std::string out = lower(c.output);
    const bool png = endsWith(out, ".png");
    const bool volumeOut = endsWith(out, ".mha") || endsWith(out, ".mhd") ||
                           endsWith(out, ".nrrd") || endsWith(out, ".nhdr") ||
                           endsWith(out, ".nii") || endsWith(out, ".nii.gz");
    if (!png && !volumeOut) {
        return reportError(makeError(
            ErrorCode::InvalidArgument,
            "output must end in .png, .mha, .mhd, .nrrd, .nhdr, .nii or .nii.gz", c.output));
    }
    if (!png && (c.slice.labels || c.layers.given())) {
        return reportError(makeError(ErrorCode::InvalidArgument,
                                     "--labels, --overlay and --segmentation need a .png output",
                                     c.output));
    }
    if (auto ok = checkSliceLayers(c.layers); !ok)
        return reportError(ok.error());
    std::vector<std::string> inputs{c.slice.input.input, c.layers.overlay.file};
    std::vector<std::string> textFiles{c.slice.curve};
    c.layers.segments.files.appendFiles(inputs, textFiles);
    if (auto ok = checkOutputs(inputs, {{c.output}}, textFiles); !ok)
        return reportError(ok.error());
    auto volume = loadInput(c.slice.input);
    if (!volume)
        return reportError(volume.error());
    const ValueRange range = volume->range();
    std::optional<mpr::WindowLevel> window;
    const bool invert = png && resolveInvert(c.invert, *volume);
    if (png) {
        auto wl = resolveWindow(c.slice, range);
        if (!wl)
            return reportError(wl.error());
        window = *wl;
    }
    auto request = resolveSlice(c.slice, *volume, range);
    if (!request)
        return reportError(request.error());
    auto image = runSlice(*request, *volume);
    if (!image) {
        return reportError(withPath(std::move(image).error(),
                                    request->curved ? c.slice.curve : c.slice.input.input));
    }

    if (png) {
        std::vector<std::uint8_t> gray = mpr::windowImage(*image, *window);
        if (invert) {
            for (std::uint8_t& g : gray) g = std::uint8_t(255 - g);
        }
        if (c.slice.labels) {
            mpr::EdgeLabels labels = mpr::edgeLabels(image->geometry.u, image->geometry.v);
            if (request->curved)
                labels.top = labels.bottom = ' ';  // rows follow the curve
            mpr::drawEdgeLabels(gray, image->width, image->height, labels);
        }
        int channels = 1;
        if (c.layers.given()) {
            auto rgb = drawLayersOnSlice(c.layers, c.slice.input, *volume, *image, gray);
            if (!rgb)
                return reportError(rgb.error());
            gray = std::move(rgb).value();
            channels = 3;
        }
        auto written = io::writePng(c.output, image->width, image->height, channels, gray);
        if (!written)
            return reportError(withPath(written.error(), c.output));
        std::printf("wrote %s: %s %dx%d at %.3g mm, window W%g L%g%s\n", c.output.c_str(),
                    request->description.c_str(), image->width, image->height,
                    image->geometry.pixelSpacingMm, window->window, window->level,
                    invert ? ", inverted grey ramp" : "");
    } else {
        auto slab = sliceAsVolume(*image, request->curved ? 0 : request->reslice.slabThicknessMm);
        if (!slab)
            return reportError(withPath(slab.error(), c.output));
        auto written = io::writeVolume(*slab, c.output);
        if (!written)
            return reportError(withPath(written.error(), c.output));
        std::printf("wrote %s: %s %dx%d at %.3g mm (float32 values)%s\n", c.output.c_str(),
                    request->description.c_str(), image->width, image->height,
                    image->geometry.pixelSpacingMm,
                    image->geometry.planar
                        ? ""
                        : "; geometry is the first row's frame (the image is curved)");
    }
    return 0;
}

}  // namespace

void addSliceOptions(CLI::App& cmd, SliceCliOptions& o) {
    cmd.add_option("--plane", o.plane, "axial|coronal|sagittal|oblique")->default_val("axial");
    o.indexOpt = cmd.add_option("--index", o.index,
                                "Voxel index along the volume axis closest to the plane's axis");
    o.positionOpt = cmd.add_option(
        "--position", o.positionMm,
        "World coordinate in mm along the plane's axis (z axial, y coronal, x sagittal)");
    o.fractionOpt =
        cmd.add_option("--fraction", o.fraction, "0..1 along that volume axis (default 0.5)");
    cmd.add_option("--normal", o.normal, "Oblique plane normal X,Y,Z (LPS)");
    cmd.add_option("--point", o.point,
                   "Oblique plane point X,Y,Z in LPS mm (default: volume centre)");
    o.windowOpt = cmd.add_option("--window", o.window, "Window width (physical units, HU for CT)");
    o.levelOpt = cmd.add_option("--level", o.level, "Window level (centre)");
    std::string presets;
    for (const mpr::WindowPreset& p : mpr::windowPresets())
        presets += (presets.empty() ? "" : "|") + std::string(p.name);
    cmd.add_option("--wl-preset", o.wlPreset, "Named CT window: " + presets);
    cmd.add_option("--slab", o.slabMm,
                   "Thick-slab thickness in mm (0 = thin slice); at most 2^32 samples in all");
    cmd.add_option("--slab-mode", o.slabMode, "mip|minip|mean")->default_val("mip");
    o.pixelSpacingOpt = cmd.add_option(
        "--pixel-spacing", o.pixelSpacingMm,
        "Output pixel spacing in mm, > 0 (default: in-plane voxel spacing); the image may have at "
        "most 16384 pixels per side and 2^26 in all");
    cmd.add_option("--size", o.size,
                   "Output size WxH, centred on the plane point (default: cover the volume)");
    cmd.add_option("--interp", o.interp, "nearest|linear|cubic (cubic = Catmull-Rom)")
        ->default_val("linear");
    cmd.add_option("--curve", o.curve,
                   "Curved reformation along the polyline in this JSON file "
                   "({\"points\": [[x,y,z], ...]}, LPS mm)");
    o.curveWidthOpt =
        cmd.add_option("--width", o.curveWidthMm,
                       "Curved reformation: width across the curve in mm, > 0 (default 60)");
    cmd.add_flag("--labels", o.labels, "Draw orientation labels (A/P, L/R, S/I) on a PNG");
}

Result<mpr::WindowLevel> resolveWindow(const SliceCliOptions& o, const ValueRange& range) {
    const bool explicitWl = o.windowOpt->count() > 0 || o.levelOpt->count() > 0;
    if (!o.wlPreset.empty() && explicitWl) {
        return makeError(ErrorCode::InvalidArgument,
                         "give either --wl-preset or --window/--level, not both");
    }
    if (!o.wlPreset.empty()) {
        auto p = mpr::windowPreset(o.wlPreset);
        if (!p)
            return makeError(ErrorCode::InvalidArgument,
                             "unknown --wl-preset '" + o.wlPreset + "'");
        return *p;
    }
    if (explicitWl) {
        if (o.windowOpt->count() == 0 || o.levelOpt->count() == 0) {
            return makeError(ErrorCode::InvalidArgument, "--window and --level go together");
        }
        const mpr::WindowLevel wl{o.window, o.level};
        LUCENT_TRY(mpr::validate(wl));
        return wl;
    }
    return mpr::fullRangeWindow(range);
}

// --curve PATH.json --width MM: the straightened curved reformation along the path.
Result<SliceRequest> resolveCurve(const SliceCliOptions& o,
                                  mpr::SliceInterpolation interpolation,
                                  double background) {
    auto usage = [](std::string message) {
        return makeError(ErrorCode::InvalidArgument, std::move(message));
    };
    SliceRequest r;
    if (o.slabMm > 0)
        return usage("--slab does not apply to --curve");
    const bool widthGiven = o.curveWidthOpt && o.curveWidthOpt->count() > 0;
    if (!std::isfinite(o.curveWidthMm) || o.curveWidthMm < 0 ||
        (widthGiven && !(o.curveWidthMm > 0)))
        return usage("--width must be > 0 mm");
    LUCENT_ASSIGN_OR_RETURN(r.pathMm, readCurve(o.curve));
    r.curved = true;
    r.curvedOptions.interpolation = interpolation;
    r.curvedOptions.pixelSpacingMm = o.pixelSpacingMm;
    r.curvedOptions.widthMm = o.curveWidthMm;
    r.curvedOptions.background = background;
    r.curvedOptions.threads = o.input.threads;
    r.description = "curved";
    // Validate the path now (fewer than two points, outside the volume) so nothing is
    // written on failure; the sampling itself happens in runSlice.
    if (r.pathMm.size() < 2) {
        return makeError(
            ErrorCode::InvalidArgument,
            "the curve has " + std::to_string(r.pathMm.size()) + " point(s); it needs at least 2",
            o.curve);
    }
    return r;
}

// The plane of --plane with --index, --position or --fraction (or --normal and --point).
Result<mpr::Plane> resolvePlane(const SliceCliOptions& o,
                                const Volume& volume,
                                mpr::Orientation orientation) {
    auto usage = [](std::string message) {
        return makeError(ErrorCode::InvalidArgument, std::move(message));
    };
    const int chosen = int(o.indexOpt->count() > 0) + int(o.positionOpt->count() > 0) +
                       int(o.fractionOpt->count() > 0);
    if (chosen > 1)
        return usage("give at most one of --index, --position and --fraction");
    if (orientation == mpr::Orientation::Oblique) {
        if (chosen > 0)
            return usage(
                "an oblique plane takes --normal and --point, not --index/--position/--fraction");
        if (o.normal.empty())
            return usage("--plane oblique needs --normal X,Y,Z");
        LUCENT_ASSIGN_OR_RETURN(const Vec3d normal, parseTriple(o.normal, "--normal"));
        Vec3d point = volume.worldFromIndex().apply({0.5 * double(volume.dims().x - 1),
                                                     0.5 * double(volume.dims().y - 1),
                                                     0.5 * double(volume.dims().z - 1)});
        if (!o.point.empty()) {
            LUCENT_ASSIGN_OR_RETURN(point, parseTriple(o.point, "--point"));
        }
        return mpr::Plane::oblique(normal, point);
    } else {
        if (!o.normal.empty() || !o.point.empty())
            return usage("--normal and --point need --plane oblique");
        if (o.indexOpt->count() > 0) {
            if (o.index != std::floor(o.index))
                return usage("--index must be a whole number");
            return mpr::planeAtIndex(orientation, volume.geometry(), o.index);
        } else if (o.positionOpt->count() > 0) {
            return mpr::planeAtPosition(orientation, volume.geometry(), o.positionMm);
        } else {
            return mpr::planeAtFraction(orientation, volume.geometry(), o.fraction);
        }
    }
}

Result<SliceRequest> resolveSlice(const SliceCliOptions& o,
                                  const Volume& volume,
                                  const ValueRange& range) {
    const std::string& input = o.input.input;
    auto usage = [](std::string message) {
        return makeError(ErrorCode::InvalidArgument, std::move(message));
    };
    SliceRequest r;
    auto interp = mpr::sliceInterpolationFromString(o.interp);
    if (!interp)
        return usage("--interp must be nearest, linear or cubic, got '" + o.interp + "'");
    auto slabMode = mpr::slabModeFromString(o.slabMode);
    if (!slabMode)
        return usage("--slab-mode must be mip, minip or mean, got '" + o.slabMode + "'");
    if (!std::isfinite(o.slabMm) || o.slabMm < 0)
        return usage("--slab must be a thickness >= 0 mm");
    // 0 is the default ("the voxel spacing"), not a value to ask for.
    const bool spacingGiven = o.pixelSpacingOpt && o.pixelSpacingOpt->count() > 0;
    if (!std::isfinite(o.pixelSpacingMm) || o.pixelSpacingMm < 0 ||
        (spacingGiven && !(o.pixelSpacingMm > 0)))
        return usage("--pixel-spacing must be > 0 mm");
    int width = 0, height = 0;
    if (!o.size.empty()) {
        // The same limit as mpr::kMaxSliceSide.
        LUCENT_ASSIGN_OR_RETURN(const auto size, parseSize(o.size));
        std::tie(width, height) = size;
    }
    const double background = range.min;

    if (!o.curve.empty())
        return resolveCurve(o, *interp, background);

    auto orientation = mpr::orientationFromString(o.plane);
    if (!orientation)
        return usage("--plane must be axial, coronal, sagittal or oblique, got '" + o.plane + "'");
    LUCENT_ASSIGN_OR_RETURN(r.plane, withPath(resolvePlane(o, volume, *orientation), input));
    if (!mpr::planeExtent(r.plane, volume.geometry())) {
        const mpr::Interval span =
            mpr::volumeSpanAlong(volume.geometry(), r.plane.originMm, r.plane.normal);
        char msg[200];
        std::snprintf(msg, sizeof msg,
                      "the plane misses the volume (the volume lies %.2f .. %.2f mm from it along "
                      "the normal)",
                      span.lower, span.upper);
        return makeError(ErrorCode::InvalidArgument, msg, input);
    }
    r.reslice.interpolation = *interp;
    r.reslice.pixelSpacingMm = o.pixelSpacingMm;
    r.reslice.width = width;
    r.reslice.height = height;
    r.reslice.slabThicknessMm = o.slabMm;
    r.reslice.slabMode = *slabMode;
    r.reslice.background = background;
    r.reslice.threads = o.input.threads;
    r.description = mpr::toString(*orientation);
    if (o.slabMm > 0)
        r.description += std::string(" ") + mpr::toString(*slabMode) + " slab";
    return r;
}

Result<mpr::SliceImage> runSlice(const SliceRequest& request, const Volume& volume) {
    if (request.curved)
        return mpr::curvedReformat(volume, request.pathMm, request.curvedOptions);
    return mpr::reslice(volume, request.plane, request.reslice);
}

void registerSlice(CLI::App& app) {
    auto c = std::make_shared<SliceCommand>();
    auto* cmd =
        app.add_subcommand("slice",
                           "Multiplanar reformatting: a plane, thick slab or curved reformat "
                           "of INPUT as a windowed PNG or a float32 .mha/.nrrd");
    addInputOptions(*cmd, c->slice.input);
    cmd->add_option("-o,--output", c->output,
                    "Output .png (windowed), .mha or .nrrd (values with geometry)")
        ->required();
    addSliceOptions(*cmd, c->slice);
    cmd->add_option("--invert", c->invert,
                    "PNG grey ramp: auto (lowest value white for DICOM MONOCHROME1), on or off; "
                    "values are never changed")
        ->default_val("auto")
        ->check(CLI::IsMember({"auto", "on", "off"}));
    addOverlayOptions(*cmd, c->layers.overlay);
    addSegmentDrawOptions(*cmd, c->layers.segments);
    cmd->callback([c] { exitCode() = runSliceCommand(*c); });
}

}  // namespace lucent::cli
