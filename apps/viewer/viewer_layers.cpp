// ViewerWindow's layers: reading segmentations and an overlay (on a loader thread each; the
// segmentations one after the other, in order, each added as a layer; a newer overlay
// cancelling), their defaults (those of `lucent slice`), the Layers group and the three views.
// The drawing is slice_layers.cpp's.
#include <lucent/io/open.h>
#include <lucent/overlay/default_style.h>
#include <lucent/render/segment_layer.h>
#include <lucent/scene/scene_file.h>
#include <lucent/segment/color_table.h>
#include <lucent/segment/slicer_segmentation.h>

#include <QFileDialog>
#include <QStatusBar>
#include <algorithm>
#include <cmath>

#include "viewer_window.h"

namespace lucent::viewer {

struct ViewerWindow::LoadedSegmentation {
    std::shared_ptr<const segment::LabelMap> labels;
    segment::ColorTable colors;
};

struct ViewerWindow::LoadedOverlay {
    std::shared_ptr<const Volume> volume;
    overlay::OverlayStyle style;
};

namespace {

io::ReadOptions layerReadOptions(std::uint64_t gen, const std::atomic<std::uint64_t>& current) {
    io::ReadOptions options;
    options.progress = [gen, &current](double) { return gen == current.load(); };
    return options;
}

QString fileName(const std::filesystem::path& path) {
    return QString::fromStdString(path.filename().string());
}

}  // namespace

Result<ViewerWindow::LoadedSegmentation> ViewerWindow::readSegmentation(
    const SegmentationRequest& request,
    std::uint64_t gen,
    const std::atomic<std::uint64_t>& current) {
    LUCENT_ASSIGN_OR_RETURN(Volume volume, io::open(request.path, layerReadOptions(gen, current)));
    LUCENT_ASSIGN_OR_RETURN(segment::LabelMap labels,
                            segment::LabelMap::fromVolume(std::move(volume), request.path));
    LoadedSegmentation s;
    s.labels = std::make_shared<const segment::LabelMap>(std::move(labels));
    // A Slicer segmentation names its segments; a colour table overrides them (as the CLI).
    if (segment::isSlicerSegmentation(request.path)) {
        LUCENT_ASSIGN_OR_RETURN(s.colors, segment::readSlicerSegmentTable(request.path));
    }
    if (!request.colors.empty()) {
        LUCENT_ASSIGN_OR_RETURN(const auto table, segment::readColorTable(request.colors));
        s.colors.override(table);
    }
    return s;
}

Result<ViewerWindow::LoadedOverlay> ViewerWindow::readOverlay(
    const OverlayRequest& request, std::uint64_t gen, const std::atomic<std::uint64_t>& current) {
    LUCENT_ASSIGN_OR_RETURN(Volume volume, io::open(request.path, layerReadOptions(gen, current)));
    LoadedOverlay o;
    o.style = overlay::defaultStyleFor(volume);  // the CLI's defaults
    if (request.range) {
        o.style.low = request.range->first;
        o.style.high = request.range->second;
    }
    if (request.colormap)
        o.style.colormap = *request.colormap;
    if (request.opacity)
        o.style.opacity = *request.opacity;
    if (auto ok = overlay::validate(o.style); !ok) {
        return makeError(ErrorCode::InvalidArgument,
                         request.path.string() + ": " + ok.error().message);
    }
    o.volume = std::make_shared<const Volume>(std::move(volume));
    return o;
}

bool ViewerWindow::showSegmentation(const SegmentationRequest& request,
                                    Result<LoadedSegmentation> loaded) {
    if (!loaded) {
        showError(loaded.error().describe());
        return false;
    }
    if (layers_.segmentations.size() >= scene::kMaxSegmentations) {
        showError(request.path.string() + ": " + std::to_string(scene::kMaxSegmentations) +
                  " segmentations are shown already (the most a scene holds); remove one first");
        return false;
    }
    SliceSegmentation layer;
    layer.labels = loaded->labels;
    layer.colors = loaded->colors;
    layer.name = request.path.filename().string();
    if (request.opacity)
        layer.options.opacity = *request.opacity;
    if (request.outline)
        layer.options.outline = *request.outline;
    for (const int label : request.hidden) {
        auto style = layer.colors.styleOf(label);
        style.visible = false;
        layer.colors.set(label, style);
    }
    // The CLI's palette offsets: the highest label of the earlier layers, added up.
    int offset = 0;
    if (!segmentationSources_.empty()) {
        const auto& last = segmentationSources_.back();
        const auto& lastLabels = layers_.segmentations.back().labels->labels();
        offset = last.paletteOffset + (lastLabels.empty() ? 0 : lastLabels.back());
    }
    segmentationSources_.push_back({request, loaded->colors, offset});
    layers_.segmentations.push_back(std::move(layer));
    nameSegmentationLabels();
    for (auto* v : {axial_, coronal_, sagittal_}) v->setLayers(layers_);
    showLayersIn3d();
    layersPanel_->showLayers(layers_, fileName(overlayRequest_.path),
                             int(layers_.segmentations.size()) - 1);  // the new one picked
    const auto& shown = *layers_.segmentations.back().labels;
    QString message = QString("segmentation %1: %2 labels")
                          .arg(fileName(request.path))
                          .arg(shown.labels().size());
    if (volume_ && !segment::overlaps(volume_->geometry(), shown.geometry()))
        message += " (does not overlap the volume in patient space)";
    statusBar()->showMessage(message, 8000);
    return true;
}

void ViewerWindow::nameSegmentationLabels() {
    const bool several = layers_.segmentations.size() > 1;
    for (std::size_t i = 0; i < layers_.segmentations.size(); ++i) {
        SliceSegmentation& layer = layers_.segmentations[i];
        const SegmentationSource& source = segmentationSources_[i];
        segment::ColorTable colors = source.colorsRead;
        const auto& present = layer.labels->labels();
        if (several)
            segment::nameAfterFile(colors, present, source.request.path, source.paletteOffset);
        for (const int label : present) {
            if (!layer.colors.styleOf(label).visible) {
                auto style = colors.styleOf(label);
                style.visible = false;
                colors.set(label, style);
            }
        }
        layer.colors = std::move(colors);
    }
}

bool ViewerWindow::removeSegmentation(int index) {
    if (index < 0 || std::size_t(index) >= layers_.segmentations.size())
        return false;
    const QString name = QString::fromStdString(layers_.segmentations[std::size_t(index)].name);
    layers_.segmentations.erase(layers_.segmentations.begin() + index);
    segmentationSources_.erase(segmentationSources_.begin() + index);
    nameSegmentationLabels();
    for (auto* v : {axial_, coronal_, sagittal_}) v->setLayers(layers_);
    showLayersIn3d();
    layersPanel_->showLayers(layers_, fileName(overlayRequest_.path), index);
    statusBar()->showMessage(QString("segmentation %1 removed").arg(name), 8000);
    return true;
}

std::vector<ViewerWindow::SegmentationRequest> ViewerWindow::segmentationRequests() const {
    std::vector<SegmentationRequest> requests;
    for (const auto& source : segmentationSources_) requests.push_back(source.request);
    return requests;
}

bool ViewerWindow::showOverlay(const OverlayRequest& request, Result<LoadedOverlay> loaded) {
    if (!loaded) {
        showError(loaded.error().describe());
        return false;
    }
    layers_.overlay = loaded->volume;
    layers_.overlayStyle = loaded->style;
    overlayRequest_ = request;
    applyLayers();
    QString message = QString("overlay %1").arg(fileName(request.path));
    if (volume_ && !segment::overlaps(volume_->geometry(), layers_.overlay->geometry()))
        message += " (does not overlap the volume in patient space)";
    overlayModeNoted_ = overlayLeftOutIn3d();
    if (overlayModeNoted_)
        message += " (in 3D in composite mode only)";
    statusBar()->showMessage(message, 8000);
    return true;
}

void ViewerWindow::openSegmentationAsync(SegmentationRequest request) {
    if (!volume_ || loading_) {
        pendingSegmentations_.push_back(std::move(request));
        return;
    }
    segmentationQueue_.push_back(std::move(request));
    startNextSegmentation();
}

void ViewerWindow::startNextSegmentation() {
    if (segmentationLoading_ || segmentationQueue_.empty() || !volume_ || loading_)
        return;
    SegmentationRequest request = std::move(segmentationQueue_.front());
    segmentationQueue_.pop_front();
    const std::uint64_t gen = segmentationGeneration_.fetch_add(1) + 1;
    if (segmentationLoader_.joinable())
        segmentationLoader_.join();  // done, or cancelled by clearLayers's generation
    segmentationLoading_ = true;
    statusBar()->showMessage(
        QString("loading the segmentation %1 ...").arg(fileName(request.path)));
    const Volume* shown = volume_.get();
    segmentationLoader_ = std::thread([this, gen, shown, request] {
        auto loaded = std::make_shared<Result<LoadedSegmentation>>(
            readSegmentation(request, gen, segmentationGeneration_));
        QMetaObject::invokeMethod(
            this,
            [this, gen, shown, request, loaded] {
                if (gen != segmentationGeneration_.load())
                    return;
                segmentationLoading_ = false;
                if (volume_.get() != shown)
                    return;  // a new volume came meanwhile: it opens without layers
                showSegmentation(request, std::move(*loaded));
                startNextSegmentation();  // a failed one does not stop the others
            },
            Qt::QueuedConnection);
    });
}

void ViewerWindow::openOverlayAsync(OverlayRequest request) {
    if (!volume_ || loading_) {
        pendingOverlay_ = std::move(request);
        return;
    }
    const std::uint64_t gen = overlayGeneration_.fetch_add(1) + 1;
    if (overlayLoader_.joinable())
        overlayLoader_.join();
    overlayLoading_ = true;
    statusBar()->showMessage(QString("loading the overlay %1 ...").arg(fileName(request.path)));
    const Volume* shown = volume_.get();
    overlayLoader_ = std::thread([this, gen, shown, request] {
        auto loaded =
            std::make_shared<Result<LoadedOverlay>>(readOverlay(request, gen, overlayGeneration_));
        QMetaObject::invokeMethod(
            this,
            [this, gen, shown, request, loaded] {
                if (gen != overlayGeneration_.load())
                    return;
                overlayLoading_ = false;
                if (volume_.get() != shown)
                    return;
                showOverlay(request, std::move(*loaded));
            },
            Qt::QueuedConnection);
    });
}

bool ViewerWindow::openSegmentation(SegmentationRequest request) {
    // Its own generation: a read on the loader thread goes on.
    const std::atomic<std::uint64_t> current{1};
    return showSegmentation(request, readSegmentation(request, 1, current));
}

bool ViewerWindow::openOverlay(OverlayRequest request) {
    const std::uint64_t gen = overlayGeneration_.fetch_add(1) + 1;
    return showOverlay(request, readOverlay(request, gen, overlayGeneration_));
}

void ViewerWindow::startPendingLayers() {
    auto pending = std::move(pendingSegmentations_);
    pendingSegmentations_.clear();
    for (auto& request : pending) segmentationQueue_.push_back(std::move(request));
    startNextSegmentation();
    if (pendingOverlay_) {
        auto request = std::move(*pendingOverlay_);
        pendingOverlay_.reset();
        openOverlayAsync(std::move(request));
    }
}

void ViewerWindow::clearLayers() {
    // Loads in progress are for the previous volume: cancelled.
    segmentationGeneration_.fetch_add(1);
    overlayGeneration_.fetch_add(1);
    segmentationLoading_ = overlayLoading_ = false;
    segmentationQueue_.clear();
    if (layers_.empty() && segmentationSources_.empty() && overlayRequest_.path.empty())
        return;  // nothing shown: no reslice of the outgoing volume
    layers_ = {};
    segmentationSources_.clear();
    overlayRequest_ = {};
    applyLayers();
}

// A segmentation in 3D: its visible labels in their colours, at the surface opacity (times
// each label's), over the anatomy at the anatomy opacity (as `lucent render --segmentation`;
// by default opaque over half); null without overlap.
static std::shared_ptr<const render::SegmentLayer> segmentsIn3d(
    const SliceSegmentation& s,
    const Volume& anatomy,
    const ViewerWindow::SegmentationRequest& request) {
    if (!segment::overlaps(anatomy.geometry(), s.labels->geometry()))
        return nullptr;
    auto layer = std::make_shared<render::SegmentLayer>();
    layer->labels = std::shared_ptr<const Volume>(s.labels, &s.labels->volume());
    for (const int label : s.labels->labels()) {
        const auto style = s.colors.styleOf(label);
        if (style.visible) {
            layer->shown.push_back({label,
                                    {style.color.x, style.color.y, style.color.z},
                                    double(style.opacity) * double(request.surfaceOpacity)});
        }
    }
    layer->anatomyOpacity = double(request.anatomyOpacity);
    return layer;
}

// The overlay in 3D with the Layers panel's style (as `lucent render --overlay`); none without
// one, without overlap, or with a style the renderer refuses (low not below high).
static std::optional<render::OverlayVolume> overlayIn3d(const SliceLayers& layers,
                                                        const Volume* anatomy) {
    if (!layers.overlay || !anatomy || !overlay::validate(layers.overlayStyle) ||
        !segment::overlaps(anatomy->geometry(), layers.overlay->geometry()))
        return std::nullopt;
    return render::OverlayVolume{layers.overlay, layers.overlayStyle};
}

void ViewerWindow::showLayersIn3d() {
    // Every layer (the ray meets the nearest surface of any), in order.
    RenderView::SegmentLayers segments;
    for (std::size_t i = 0; volume_ && i < layers_.segmentations.size(); ++i) {
        auto layer =
            segmentsIn3d(layers_.segmentations[i], *volume_, segmentationSources_[i].request);
        if (layer)
            segments.push_back(std::move(layer));
    }
    render_->setSegments(std::move(segments));
    render_->setOverlay(overlayIn3d(layers_, volume_.get()));  // composite mode only
}

bool ViewerWindow::overlayLeftOutIn3d() const {
    return layers_.overlay && panel_->mode() != render::RenderMode::Composite;
}

void ViewerWindow::noteOverlayMode() {
    const bool leftOut = overlayLeftOutIn3d();
    if (leftOut && !overlayModeNoted_)
        statusBar()->showMessage("the overlay is drawn in 3D in composite mode only", 8000);
    overlayModeNoted_ = leftOut;
}

void ViewerWindow::applyLayers() {
    for (auto* v : {axial_, coronal_, sagittal_}) v->setLayers(layers_);
    showLayersIn3d();
    layersPanel_->showLayers(layers_, fileName(overlayRequest_.path));
}

void ViewerWindow::recordLayers(scene::SceneFile& file) const {
    file.segmentations.clear();
    for (std::size_t i = 0; i < layers_.segmentations.size(); ++i) {
        const SliceSegmentation& layer = layers_.segmentations[i];
        const SegmentationRequest& request = segmentationSources_[i].request;
        scene::SegmentationLayer s;
        s.path = request.path.string();
        s.colors = request.colors.string();
        s.opacity = layer.options.opacity;
        s.outline = layer.options.outline;
        s.surfaceOpacity = request.surfaceOpacity;
        s.anatomyOpacity = request.anatomyOpacity;
        for (const int label : layer.labels->labels()) {
            if (!layer.colors.styleOf(label).visible)
                s.hidden.push_back(label);
        }
        file.segmentations.push_back(std::move(s));
    }
    if (layers_.overlay) {
        scene::OverlayLayer o;
        o.path = overlayRequest_.path.string();
        o.colormap = overlay::toString(layers_.overlayStyle.colormap);
        o.range = std::pair{layers_.overlayStyle.low, layers_.overlayStyle.high};
        o.opacity = layers_.overlayStyle.opacity;
        file.overlay = std::move(o);
    }
}

bool ViewerWindow::openSceneLayers(const scene::SceneFile& file, bool async) {
    bool ok = true;
    for (const auto& s : file.segmentations) {
        SegmentationRequest request{s.path,   s.colors,         s.opacity,       s.outline,
                                    s.hidden, s.surfaceOpacity, s.anatomyOpacity};
        if (async)
            openSegmentationAsync(std::move(request));
        else
            ok = openSegmentation(std::move(request)) && ok;
    }
    if (const auto& o = file.overlay) {
        OverlayRequest request{o->path, o->range, {}, o->opacity};
        if (!o->colormap.empty())
            request.colormap = overlay::colormapFromString(o->colormap);
        if (async)
            openOverlayAsync(std::move(request));
        else
            ok = openOverlay(std::move(request)) && ok;
    }
    return ok;
}

void ViewerWindow::openLayerDialog(bool segmentation) {
    if (!volume_) {
        showError("open a volume first");
        return;
    }
    if (segmentation && layers_.segmentations.size() >= scene::kMaxSegmentations) {
        showError(std::to_string(scene::kMaxSegmentations) +
                  " segmentations are shown already (the most a scene holds); remove one first");
        return;
    }
    const QString filter = "Volumes (*.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd);;All files (*)";
    const QString path = QFileDialog::getOpenFileName(
        this, segmentation ? "Open segmentation" : "Open overlay", {}, filter);
    if (path.isEmpty())
        return;
    if (!segmentation) {
        openOverlayAsync({path.toStdString(), {}, {}, {}});
        return;
    }
    // The colour table is optional: cancel keeps the file's own names or the defaults.
    const QString colors = QFileDialog::getOpenFileName(
        this, "Colour table for the labels (cancel: none)", QFileInfo(path).absolutePath(),
        "Colour tables (*.json *.txt *.ctbl *.lut);;All files (*)");
    openSegmentationAsync({path.toStdString(), colors.toStdString(), {}, {}, {}});
}

}  // namespace lucent::viewer
