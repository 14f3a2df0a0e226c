// Measurements on the slice views (as Slicer's markups and Horos's ROIs): a ruler (length in
// mm), an angle (degrees at the middle point) and rectangle / ellipse ROIs with the statistics
// of the voxels they enclose. The points are world LPS mm picked on a slice, so lengths follow
// the volume's spacing and direction; scene files store them (scene::Measurement) and the
// values are measured again from the volume. Export: CSV and JSON, written atomically.
#pragma once

#include <lucent/core/result.h>
#include <lucent/mpr/plane.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/volume.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lucent::viewer {

// What a left button does in a slice view: move the crosshair, or draw a measurement.
enum class MeasureTool { Crosshair, Ruler, Angle, Rectangle, Ellipse };
const char* toString(MeasureTool tool);  // "crosshair", "ruler", ... (scene::Measurement::kind)
std::optional<mpr::Orientation> viewOrientation(const std::string& view);
const char* viewName(mpr::Orientation orientation);  // "axial", ...

// The statistics of an ROI: the voxels of the slice's voxel layer whose centres, projected on
// the view's plane, lie inside the shape. stdDev is the population standard deviation (over
// n, not n - 1); areaMm2 is the shape's own area (w * h, or pi/4 * w * h for an ellipse).
struct RoiStats {
    std::int64_t voxels = 0;
    double mean = 0, stdDev = 0, min = 0, max = 0;
    double areaMm2 = 0;
};

double rulerLengthMm(const scene::Measurement& m);
double angleDeg(const scene::Measurement& m);  // at pointsMm[1], 0..180
double roiAreaMm2(const scene::Measurement& m);
// Whether a world point (projected on the measurement's plane) lies in the rectangle / ellipse.
bool roiContains(const scene::Measurement& m, const Vec3d& pointMm);
// Visits one voxel layer, bounded by the ROI's box: at most the layer's voxel count, so a few
// milliseconds even for a 1024^2 layer. InvalidArgument: not an ROI, the layer is outside the
// volume, or no voxel centre falls inside.
Result<RoiStats> roiStats(const Volume& volume, const scene::Measurement& m);

// A measurement with its value(s) on the current volume.
struct MeasuredItem {
    scene::Measurement measurement;
    std::optional<RoiStats> stats;  // ROIs
    std::string error;              // ROIs whose statistics could not be taken
    std::uint64_t id = 0;           // the window's, to match a worker's result (roi_stats_worker.h)
    bool pending = false;           // an ROI being measured on the worker (error says so)
};
MeasuredItem measure(const Volume& volume, scene::Measurement m);
// The table's and the slice label's text: "23.45 mm", "90.0°", "mean 40.2 sd 3.1 ...".
std::string valueText(const MeasuredItem& item);
// CSV (one line per measurement, header first) and JSON ({"measurements": [...]}).
std::string measurementsCsv(const std::vector<MeasuredItem>& items);
std::string measurementsJson(const std::vector<MeasuredItem>& items);
// Written atomically by the extension (.csv or .json); InvalidArgument for another one.
Result<void> exportMeasurements(const std::filesystem::path& path,
                                const std::vector<MeasuredItem>& items);

}  // namespace lucent::viewer
