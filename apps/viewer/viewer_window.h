// ViewerWindow: the main window. A 2x2 grid (3D, axial, coronal, sagittal), a side panel with
// the slice window, the standard view and the appearance panel (AppearancePanel: preset, mode,
// transfer-function editor, shading, quality, crop, planes), File > Open (file or folder) and
// a status bar with the position and voxel value under the cursor.
#pragma once

#include <lucent/core/parallel.h>
#include <lucent/endoscopy/fly_through.h>
#include <lucent/io/dicom.h>
#include <lucent/render/render_options.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/volume.h>

#include <QAbstractButton>
#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QGridLayout>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMessageBox>
#include <QProgressBar>
#include <QTimer>
#include <atomic>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "appearance_panel.h"
#include "crop_overlay.h"
#include "denoise_panel.h"
#include "denoise_worker.h"
#include "fly_camera.h"
#include "layers_panel.h"
#include "measurement_table.h"
#include "measurements.h"
#include "recent_files.h"
#include "render_view.h"
#include "roi_stats_worker.h"
#include "slice_view.h"
#include "undo_stack.h"

namespace lucent::viewer {

class StudyBrowser;
class PresetGallery;

class ViewerWindow : public QMainWindow {
public:
    explicit ViewerWindow(QWidget* parent = nullptr);
    ~ViewerWindow() override;

    // Reads any supported input with lucent::io::open. On failure the reader's one-line message
    // goes to the status bar (and a message box unless error dialogs are off) and the current
    // volume stays loaded; returns false.
    bool openPath(const std::filesystem::path& path);
    // The same on a loader thread, with a progress bar in the status bar (File > Open, drag and
    // drop, the command line). A newer load supersedes one in progress.
    // A folder holding several DICOM series asks chooseSeries which one to read (nullopt:
    // cancel); without a chooser the series with most images is read.
    void openPathAsync(const std::filesystem::path& path);
    // The same with reader options (a series, single-file reading, an image stack's spacing
    // and orientation, raw settings); the callbacks in them are replaced by the viewer's. The
    // series listing of a folder runs on the loader thread too, cancelled by a newer load.
    void openPathAsync(const std::filesystem::path& path, io::ReadOptions options);
    bool openPath(const std::filesystem::path& path, io::ReadOptions options);
    // The reader options the current volume was read with (scene files record them).
    const io::ReadOptions& readOptions() const { return readOptions_; }
    using SeriesChooser =
        std::function<std::optional<std::string>(const std::vector<io::DicomSeriesSummary>&)>;
    void setSeriesChooser(SeriesChooser chooser) { chooseSeries_ = std::move(chooser); }
    // The interactive chooser: a list of description, modality, images and size (each item
    // keeps its series UID: two series with the same label stay apart).
    static SeriesChooser dialogSeriesChooser(QWidget* parent);

    // File > Browse DICOM folder (viewer_browser.cpp, study_browser.h): the patient / study /
    // series tree of a folder, scanned on a worker; a double-click loads the series.
    void browseDicomFolder(const std::filesystem::path& root);
    StudyBrowser* studyBrowser();  // created on first use

    // View > Preset gallery (viewer_gallery.cpp, preset_gallery.h): the shown volume under
    // each preset of its modality, rendered small on a worker; a click applies the preset.
    // A new volume re-renders it while it is open.
    void showPresetGallery();
    PresetGallery* presetGallery();  // created on first use

    // Oblique MPR (oblique_mpr.cpp): turns the three slice views' planes together by an angle
    // about a view's normal through the crosshair (Ctrl+drag in that view), and back.
    void rotateSlices(SliceView* view, double angleRad);
    void resetSliceRotation();
    QAction* resetRotationAction() const { return resetRotationAction_; }

    // The bar over the views with the reader's warnings for the current volume (an image
    // stack's assumed 1 mm spacing, resampled DICOM slices, ...); for image stacks and raw
    // files with an "Edit geometry..." button (spacing and stack orientation, then a reload).
    QWidget* warningBar() const { return warningBar_; }
    QString warningText() const;
    QAbstractButton* editGeometryButton() const { return editGeometryButton_; }
    void editGeometryDialog();
    // Reloads the current input with this spacing and stack orientation (and file order).
    void reloadWithGeometry(const Vec3d& spacingMm,
                            const std::string& stackOrientation,
                            bool flipSlices);
    QProgressBar* progressBar() const { return progress_; }
    bool loading() const { return loading_; }
    // Shows a new volume. Everything that belongs to a volume starts fresh (preset and mode
    // back to automatic, shift, edited curves, crop, window/level "default", the 3D camera);
    // what belongs to the user stays (layout, the side column). inputPath: what scenes record.
    void setVolume(std::shared_ptr<const Volume> volume,
                   const QString& title,
                   const std::string& inputPath = {});
    std::shared_ptr<const Volume> volume() const { return volume_; }
    // Options for the 3D view (from a scene file); keeps the panel's choices in sync. Without a
    // volume, or while one loads, they wait for the volume being opened and apply to it.
    void setRenderOptions(const render::RenderOptions& options);
    // The slice views' window/level (all three), shown in the W and L boxes; custom: the W/L
    // box then says "custom" (a right-drag, typed numbers).
    void setWindowLevel(const mpr::WindowLevel& windowLevel, bool custom);

    // Scene files: the same JSON `lucent render --scene` reads (input path, appearance, the
    // camera as displayed, size = the 3D view's). Loading opens the scene's input when it
    // differs from the current one, then resets the orbit to the scene's camera.
    Result<void> saveScene(const std::filesystem::path& path) const;

    // A PNG of the whole window (as on screen) or of the 3D view's last frame (its rendered
    // pixels, without the marker), written atomically (temporary file, then rename).
    enum class Screenshot { Window, View3d };
    Result<void> saveScreenshot(const std::filesystem::path& path, Screenshot what);
    Result<void> loadScene(const std::filesystem::path& path);

    // One of the six standard views ("anterior", "posterior", "left", "right", "superior",
    // "inferior") for the 3D view; clears the orbit, zoom and pan. Unknown names are ignored.
    void setStandardView(const std::string& view);
    // The toolbar button over the 3D view for a standard view (nullptr for an unknown name).
    QAbstractButton* standardViewButton(const std::string& view) const;

    // Maximises one of the four views (it fills the grid, the others are hidden); the same
    // view again, or toggleMaximised(nullptr), restores the 2x2 grid. Reachable through the
    // View menu, F11 (the view under the mouse or with focus), the button over the 3D view and
    // a double-click on a slice view.
    void toggleMaximised(QWidget* view);
    QWidget* maximisedView() const { return maximised_; }
    // Layouts (viewer_layout.cpp; View > Layout, Ctrl+1..4): the 2x2 grid, 1x3 (the 3D view
    // on the left, the three slices stacked on the right), the 3D view only, one slice view
    // only (the axial one unless given). Maximising works within any of them; a new volume
    // keeps the layout (it is the user's).
    enum class ViewLayout { Grid2x2, OneByThree, Only3d, OneSlice };
    void setViewLayout(ViewLayout layout, SliceView* slice = nullptr);
    ViewLayout viewLayout() const { return layout_; }

    // File > Open recent (viewer_help.cpp): the inputs opened, newest first; the store is set
    // by the application (RecentFiles::defaultStore), memory only otherwise.
    RecentFiles& recentFiles() { return recent_; }
    void setRecentFilesStore(const QString& iniPath);
    QMenu* recentMenu() const { return recentMenu_; }
    // Help > Keyboard shortcuts (F1): a non-modal box with shortcutsText().
    static QString shortcutsText();
    void showShortcuts();
    QMessageBox* shortcutsBox() const { return shortcutsBox_; }
    // F12: the window as a PNG in the screenshot folder (default: the Pictures folder, else the
    // working directory), named lucent-YYYYMMDD-hhmmss[-n].png; returns the path written.
    void setScreenshotFolder(const QString& folder) { screenshotFolder_ = folder; }
    Result<std::filesystem::path> quickScreenshot();

    // The isosurface of the current volume at `iso` (lucent::surface::extractIsosurface),
    // written atomically as STL, PLY or OBJ by the path's extension (LPS millimetres, as
    // `lucent surface` writes). Returns the triangle count. Runs on the calling thread.
    Result<std::size_t> exportMesh(const std::filesystem::path& path,
                                   double iso,
                                   const ProgressFn& progress = {}) const;
    // The same on a worker thread with the status bar's progress bar (File > Export isosurface
    // mesh); the outcome goes to the status bar (errors: also a message box when enabled).
    void exportMeshAsync(const std::filesystem::path& path, double iso);
    bool exporting() const { return exporting_; }
    // The iso value File > Export offers: the isosurface mode's value when set, else the
    // highest (opaque) surface of the appearance, else the middle of the value range.
    double defaultIsoValue() const;

    // Layers over the slices (viewer_layers.cpp): segmentations (integer label maps in any
    // grid, each with an optional colour table; up to scene::kMaxSegmentations, drawn in order,
    // later over earlier) and a fused overlay (any volume in any grid). The optional
    // styles are the command line's and a scene's; unset, the CLI's defaults apply (overlay
    // range 25 % to 100 % of the largest magnitude, hot or two-sided for signed values).
    struct SegmentationRequest {
        std::filesystem::path path;
        std::filesystem::path colors;  // empty: the file's own names (.seg.nrrd) or defaults
        std::optional<float> opacity;
        std::optional<bool> outline;
        std::vector<int> hidden;
        // In the 3D view (scene files' surfaceOpacity, anatomyOpacity; `render`'s defaults).
        float surfaceOpacity = 1.0f;
        float anatomyOpacity = 0.5f;
    };
    struct OverlayRequest {
        std::filesystem::path path;
        std::optional<std::pair<double, double>> range;
        std::optional<overlay::Colormap> colormap;
        std::optional<float> opacity;
    };
    // Read on a loader thread, errors as for volumes (status bar, message box). Without a
    // volume, or while one loads, they wait for it. A new volume clears the layers. A
    // segmentation is added after those shown (the requests are read one after the other, in
    // order); a new overlay replaces the one shown.
    void openSegmentationAsync(SegmentationRequest request);
    void openOverlayAsync(OverlayRequest request);
    // The same on the calling thread (headless use); false on failure (see lastError()).
    bool openSegmentation(SegmentationRequest request);
    bool openOverlay(OverlayRequest request);
    // Takes the index-th segmentation out of the views (false: no such one).
    bool removeSegmentation(int index);
    bool layersLoading() const {
        return segmentationLoading_ || !segmentationQueue_.empty() || overlayLoading_;
    }
    const SliceLayers& layers() const { return layers_; }
    // The requests of the segmentations shown (layers().segmentations's order).
    std::vector<SegmentationRequest> segmentationRequests() const;
    const std::filesystem::path& overlayPath() const { return overlayRequest_.path; }
    void clearLayers();
    // Scene files: the layers shown, and opening a scene's (async: on the loader threads).
    void recordLayers(scene::SceneFile& file) const;
    bool openSceneLayers(const scene::SceneFile& file, bool async);
    LayersPanel* layersPanel() const { return layersPanel_; }

    // Fly mode (viewer_fly.cpp; virtual endoscopy): the 3D camera becomes a 90 degree
    // perspective camera at an eye inside the volume, entered at the slice views' crosshair
    // looking along the 3D view's direction. In the 3D view W/S or Up/Down move forward/back,
    // A/D strafe, Q/E or PageUp/PageDown move up/down (W/S/A/D/Q/E also over a slice view), by
    // flyStepMm (Shift: 5 steps); a left drag turns the view (drag right looks right, up looks
    // up, the pitch clamped short of vertical); the wheel moves forward/back. The slice views
    // follow the eye and show it as a marker; a click or scroll in them moves the eye. A CT
    // switches to the `ct-endoscopy` preset when the library has it. Leaving restores the
    // camera and the appearance from before; a new volume, a scene, a standard view or Reset
    // leave it. View menu, the Fly mode button in the side column, key F.
    void setFlyMode(bool on);
    bool flyMode() const { return fly_.has_value(); }
    const std::optional<FlyCamera>& flyCamera() const { return fly_; }
    // Moves the eye to a point (clamped to the volume) and turns the view (tests, scripting).
    void flyTo(const Vec3d& eyeMm, bool coarse = false);
    void flyTurn(double dYawDeg, double dPitchDeg, bool coarse = false);
    // Fly mode with the eye at a point (clamped to the volume) looking at another (superior up,
    // as `lucent render --endoscopy`), or without one at the crosshair's new place along the 3D
    // view; waits for the volume being opened. InvalidArgument when the two points coincide.
    Result<void> startFly(const Vec3d& eyeMm, const std::optional<Vec3d>& lookAtMm);
    // A scene's fly-through (scene::EndoscopyFly, flown as `lucent render --scene` flies it:
    // endoscopy::flyThrough's frames): kept with the volume and drawn on the slice views as a
    // polyline; fly mode starts at frame 0's eye, direction and look-ahead point. In the 3D view
    // Page Down / Page Up go to the next / previous frame (Shift: 5 frames), Home / End to the
    // first / last; the free fly keys still move off the path. Save scene writes it back as
    // given; a new volume drops it. nullopt clears it. Without a volume, or while one loads, it
    // waits for the volume being opened. InvalidArgument: a path flyThrough rejects.
    Result<void> setFlyPath(std::optional<scene::EndoscopyFly> fly);
    const std::optional<scene::EndoscopyFly>& flyPath() const { return flyPath_; }
    const std::vector<endoscopy::FlyFrame>& flyFrames() const { return flyFrames_; }
    // The frame last gone to (0-based; -1: none) and whether the eye is still on it.
    int flyFrame() const { return flyFrame_; }
    bool flyOnPath() const { return fly_ && flyOnPath_; }
    // Fly mode at a frame of the fly-through; InvalidArgument without one or out of range.
    Result<void> goToFlyFrame(int frame);
    QAction* flyAction() const { return flyAction_; }
    // "Fly  eye (x, y, z) mm  value v HU  step s mm" in the status bar while flying, then
    // "  frame k of N" on a fly-through ("  off the path, frame k of N" once moved off it).
    QLabel* flyStatus() const { return flyStatus_; }
    static constexpr const char* kEndoscopyPreset = "ct-endoscopy";
    static constexpr double kFlyFastFactor = 5;  // Shift

    // Speckle reduction (viewer_denoise.cpp; lucent::denoise, as `lucent render --denoise`):
    // the side column's group, the command line's --denoise and scenes' "denoise". The volume
    // is filtered on a worker thread (progress in the group); the views keep their image until
    // the filtered volume is ready, then the 3D view, the slices (and the value under the
    // cursor), fly mode's value and Export mesh use it. A newer choice cancels the filter in
    // progress; a new volume starts with it off. While a volume loads, the choice waits for it.
    // InvalidArgument: an unknown method, a strength outside 0.1..10, no volume.
    Result<void> setDenoise(const std::optional<scene::Denoising>& denoising);
    const std::optional<scene::Denoising>& denoise() const { return denoise_; }
    bool denoising() const { return denoiseGeneration_ != 0; }  // a filter in progress
    // What the views show: the filtered volume, or volume() (always the volume as read).
    std::shared_ptr<const Volume> shownVolume() const;
    DenoisePanel* denoisePanel() const { return denoisePanel_; }

    // Measurements (viewer_measurements.cpp): the left button's tool in the slice views, the
    // list (measured on the volume as read, shown in the Measure table and on the slices),
    // scenes' "measurements", Export (CSV/JSON by extension, atomic). A new volume clears them.
    void setMeasureTool(MeasureTool tool);
    MeasureTool measureTool() const { return measureTool_; }
    const std::vector<MeasuredItem>& measurements() const { return measurements_; }
    void addMeasurement(scene::Measurement m);
    bool removeMeasurement(int index);
    void clearMeasurements();
    void setMeasurements(const std::vector<scene::Measurement>& list);
    // Highlights one (-1: none) and moves the slices to it.
    void selectMeasurement(int index);
    int selectedMeasurement() const { return selectedMeasurement_; }
    Result<void> exportMeasurements(const std::filesystem::path& path) const;
    // Large ROIs (RoiStatsWorker::kAsyncVoxels) are measured on a worker: until their values
    // arrive the row says "measuring ..." (tests wait for this to turn false).
    bool measurementsPending() const;
    MeasurementTable* measurementTable() const { return measureTable_; }

    // The slice views' thick slab (viewer_slices.cpp; thickness 0 = thin slices) and cine.
    void setSlab(double thicknessMm, mpr::SlabMode mode);
    QComboBox* slabModeBox() const { return slabModeBox_; }
    QDoubleSpinBox* slabThicknessSpin() const { return slabThickness_; }
    QComboBox* cineViewBox() const { return cineView_; }
    QDoubleSpinBox* cineFpsSpin() const { return cineFps_; }
    QAbstractButton* cineButton() const { return cinePlay_; }

    // The crop box in the views (viewer_crop.cpp, crop_overlay.h): shown while the panel's
    // "Box in views" is checked; its drags set the panel's crop (undoable, saved in scenes).
    CropOverlay* cropOverlay() const { return cropOverlay_; }
    // Mesh export (viewer_mesh.cpp): the isosurface at iso, of the voxels inside crop only
    // (nullopt: the whole volume) with the cut closed, decimated to keepFraction (0, 1] of its
    // triangles (lucent::surface::decimate). The defaults: defaultIsoValue(), the crop shown, 1.
    struct MeshExport {
        double iso = 0;
        std::optional<render::CropBox> crop;
        bool closeCut = true;
        double keepFraction = 1;
    };
    MeshExport meshExportDefaults() const;
    Result<std::size_t> exportMesh(const std::filesystem::path& path,
                                   const MeshExport& options,
                                   const ProgressFn& progress = {}) const;
    void exportMeshAsync(const std::filesystem::path& path, const MeshExport& options);

    // Undo/redo (viewer_undo.cpp; Edit menu, Ctrl+Z, Ctrl+Shift+Z or Ctrl+Y): the appearance
    // (preset, mode, curves, surfaces, shading, quality), the crop, the 3D camera and the slices'
    // window/level; a drag is one step. A new volume starts a new history.
    void undo();
    void redo();
    const UndoStack& undoStack() const { return undo_; }
    QAction* undoAction() const { return undoAction_; }
    QAction* redoAction() const { return redoAction_; }

    // Message boxes for errors (off in tests and headless use: the status bar still shows them).
    void setErrorDialogsEnabled(bool enabled) { errorDialogs_ = enabled; }
    const std::string& lastError() const { return lastError_; }

    RenderView* renderView() const { return render_; }
    SliceView* axialView() const { return axial_; }
    SliceView* coronalView() const { return coronal_; }
    SliceView* sagittalView() const { return sagittal_; }
    QComboBox* presetBox() const { return presetBox_; }
    QComboBox* modeBox() const { return modeBox_; }
    QComboBox* viewBox() const { return viewBox_; }
    QComboBox* windowBox() const { return windowBox_; }
    QDoubleSpinBox* windowSpin() const { return windowSpin_; }
    QDoubleSpinBox* levelSpin() const { return levelSpin_; }
    QLabel* infoLabel() const { return infoLabel_; }
    AppearancePanel* appearancePanel() const { return panel_; }

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    // The constructor's pieces.
    QLayout* buildViewGrid(QWidget* central);
    QWidget* buildSideColumn(QWidget* central);  // the View group and the appearance panel
    void connectSideColumn();
    void connectViews();
    void buildMenus();
    void buildRecentMenu(QMenu* file);  // viewer_help.cpp
    void rebuildRecentMenu();
    void buildLayoutMenu(QMenu* view);  // viewer_layout.cpp
    void placeViews();                  // the cells of layout_ (both grid layouts)
    void buildHelpMenu();
    void quickScreenshotAction();
    void showError(const std::string& message);
    void setCrosshair(const Vec3d& pointMm);
    void openDialog(bool folder);
    void browseDicomDialog();              // viewer_browser.cpp
    void buildObliqueMpr(QMenu* view);     // oblique_mpr.cpp
    void buildPresetGallery(QMenu* view);  // viewer_gallery.cpp
    void refreshPresetGallery(bool viewCamera);
    void saveScreenshotDialog(Screenshot what);
    void loaded(const std::filesystem::path& path, Result<Volume> volume);
    void exportMeshDialog();
    QWidget* gridCell(QWidget* view) const;
    void showWindowLevel(const mpr::WindowLevel& windowLevel);  // the W and L boxes only
    void updateViewBox();  // the standard view's name, or "custom" once orbited
    // viewer_fly.cpp
    void buildFlyMode();  // the action and the status label (before the view grid)
    bool flyEvent(QObject* watched, QEvent* event);  // true: the event was fly mode's
    Result<void> enterFly(const Vec3d& eyeMm, const Vec3d& forward, const Vec3d& up);
    void enterFly(const FlyCamera& camera);
    void clearFlyPath();  // the fly-through and its polyline (a new volume)
    void endFly(bool restoreAppearance);
    void showFly(bool coarse);  // the camera, slices, markers and status from fly_
    // viewer_loading.cpp: the loader thread's options, the warning bar.
    io::ReadOptions loaderOptions(io::ReadOptions options,
                                  std::uint64_t generation,
                                  std::shared_ptr<std::vector<std::string>> warnings);
    void startLoad(const std::filesystem::path& path,
                   io::ReadOptions options,
                   std::uint64_t generation);
    void buildWarningBar();
    void showWarnings(const std::vector<std::string>& warnings);
    // viewer_crop.cpp, viewer_undo.cpp
    void buildCropBox();
    void noteCropOnTiltedSlices();  // the status line says why the box is not on a slice
    void buildUndo();
    void resetUndo();  // a new volume: its state is the first
    void scheduleUndoRecord(int delayMs = 0);
    void recordUndo();
    ViewState viewState() const;
    void restoreViewState(const ViewState& state);
    void updateUndoActions();
    // viewer_measurements.cpp, viewer_slices.cpp
    QWidget* buildMeasurePanel(QWidget* parent);
    void showMeasurements();                           // the list to the table and the views
    MeasuredItem measureOrPost(scene::Measurement m);  // with an id; large ROIs: pending
    void roiMeasured(std::uint64_t id, MeasuredItem item);
    void exportMeasurementsDialog();
    QWidget* buildSlicePanel(QWidget* parent);
    void applySlabControls();
    // viewer_denoise.cpp
    QWidget* buildDenoisePanel(QWidget* parent);
    DenoiseWorker& denoiser();                                            // started on first use
    void applyDenoise(const std::optional<scene::Denoising>& denoising);  // to volume_, valid
    void showDenoised(std::uint64_t generation, Result<Volume> filtered);
    void showFiltered(std::shared_ptr<const Volume> filtered, const scene::Denoising& with);
    void resetDenoise();  // off, for a new volume
    // viewer_layers.cpp
    struct LoadedSegmentation;
    struct LoadedOverlay;
    static Result<LoadedSegmentation> readSegmentation(const SegmentationRequest& request,
                                                       std::uint64_t generation,
                                                       const std::atomic<std::uint64_t>& current);
    static Result<LoadedOverlay> readOverlay(const OverlayRequest& request,
                                             std::uint64_t generation,
                                             const std::atomic<std::uint64_t>& current);
    bool showSegmentation(const SegmentationRequest& request, Result<LoadedSegmentation> loaded);
    void startNextSegmentation();  // the queue's first request on the loader thread
    // With several segmentations, their unnamed labels are named after their file in colours
    // that differ between layers (as the CLI); the labels hidden stay hidden.
    void nameSegmentationLabels();
    bool showOverlay(const OverlayRequest& request, Result<LoadedOverlay> loaded);
    void startPendingLayers();  // the requests made before the volume was shown
    void applyLayers();         // layers_ to the three views and the panel
    void openLayerDialog(bool segmentation);
    // The layers in the 3D view: the segmentation's visible labels, the overlay in composite
    // mode (viewer_layers.cpp).
    void showLayersIn3d();
    // Says once on the status line that the overlay is left out of 3D outside composite mode.
    void noteOverlayMode();
    bool overlayLeftOutIn3d() const;

    RenderView* render_ = nullptr;
    QWidget* renderHost_ = nullptr;  // the 3D view with its toolbar: the grid cell
    QGridLayout* grid_ = nullptr;
    std::vector<std::pair<std::string, QAbstractButton*>> viewButtons_;
    SliceView* axial_ = nullptr;
    SliceView* coronal_ = nullptr;
    SliceView* sagittal_ = nullptr;
    AppearancePanel* panel_ = nullptr;
    QComboBox* presetBox_ = nullptr;  // the panel's
    QComboBox* modeBox_ = nullptr;
    QComboBox* windowBox_ = nullptr;
    QComboBox* viewBox_ = nullptr;
    QDoubleSpinBox* windowSpin_ = nullptr;
    QDoubleSpinBox* levelSpin_ = nullptr;
    std::optional<render::RenderOptions> pendingOptions_;  // for the volume being opened
    QProgressBar* progress_ = nullptr;
    QWidget* maximised_ = nullptr;
    ViewLayout layout_ = ViewLayout::Grid2x2;
    SliceView* oneSlice_ = nullptr;  // the one slice layout's view
    RecentFiles recent_;
    QMenu* recentMenu_ = nullptr;
    QMessageBox* shortcutsBox_ = nullptr;
    QString screenshotFolder_;
    std::optional<std::vector<scene::Measurement>> pendingMeasurements_;  // for the volume loading
    QLabel* frameLabel_ = nullptr;
    QLabel* infoLabel_ = nullptr;
    std::shared_ptr<const Volume> volume_;
    std::string inputPath_;  // the volume's input, as scenes record it
    mpr::WindowLevel defaultWindow_;
    std::string lastError_;
    bool errorDialogs_ = true;
    bool loading_ = false;
    std::atomic<std::uint64_t> loadGeneration_{0};
    std::thread loader_;
    std::atomic<std::uint64_t> exportGeneration_{0};
    std::thread exporter_;
    bool exporting_ = false;
    SeriesChooser chooseSeries_;
    StudyBrowser* studyBrowser_ = nullptr;  // a child window, created on first use
    QAction* resetRotationAction_ = nullptr;
    PresetGallery* presetGallery_ = nullptr;  // a child window, created on first use
    io::ReadOptions readOptions_;             // the current volume's (no callbacks)
    std::filesystem::path readPath_;          // and its input
    io::ReadOptions pendingReadOptions_;      // the load in progress
    std::vector<std::string> pendingWarnings_;
    QWidget* warningBar_ = nullptr;
    QLabel* warningLabel_ = nullptr;
    QAbstractButton* editGeometryButton_ = nullptr;
    LayersPanel* layersPanel_ = nullptr;
    std::optional<FlyCamera> fly_;
    std::optional<render::RenderOptions> flyRestoreOptions_;  // set when fly mode switched preset
    std::optional<QPoint> flyDrag_;
    std::optional<std::pair<Vec3d, std::optional<Vec3d>>> pendingFly_;  // eye, look-at
    QAction* flyAction_ = nullptr;
    QLabel* flyStatus_ = nullptr;
    std::optional<scene::EndoscopyFly> flyPath_;         // the scene's fly-through, as given
    std::optional<scene::EndoscopyFly> pendingFlyPath_;  // for the volume being opened
    std::vector<endoscopy::FlyFrame> flyFrames_;         // flyPath_ flown
    int flyFrame_ = -1;
    bool flyOnPath_ = false;  // the eye is at flyFrames_[flyFrame_] with its direction
    SliceLayers layers_;
    // Each shown segmentation's request and colour table as read (before the naming after
    // its file), in layers_.segmentations's order; the palette offset is fixed when it is
    // added, so that removing a layer leaves the others' colours as they are.
    struct SegmentationSource {
        SegmentationRequest request;
        segment::ColorTable colorsRead;
        int paletteOffset = 0;
    };
    std::vector<SegmentationSource> segmentationSources_;
    OverlayRequest overlayRequest_;
    std::vector<SegmentationRequest> pendingSegmentations_;  // waiting for the volume
    std::deque<SegmentationRequest> segmentationQueue_;      // for this volume, not yet read
    std::optional<OverlayRequest> pendingOverlay_;
    bool segmentationLoading_ = false;  // one of the queue's on the loader thread
    bool overlayLoading_ = false;
    bool overlayModeNoted_ = false;  // the "composite mode only" line was shown
    std::atomic<std::uint64_t> segmentationGeneration_{0};
    std::atomic<std::uint64_t> overlayGeneration_{0};
    std::thread segmentationLoader_;
    std::thread overlayLoader_;
    // Measurements (viewer_measurements.cpp) and the slab / cine controls (viewer_slices.cpp).
    std::vector<MeasuredItem> measurements_;
    int selectedMeasurement_ = -1;
    MeasureTool measureTool_ = MeasureTool::Crosshair;
    MeasurementTable* measureTable_ = nullptr;
    QComboBox* slabModeBox_ = nullptr;
    QDoubleSpinBox* slabThickness_ = nullptr;
    QComboBox* cineView_ = nullptr;
    QDoubleSpinBox* cineFps_ = nullptr;
    QAbstractButton* cinePlay_ = nullptr;
    // Speckle reduction (viewer_denoise.cpp).
    DenoisePanel* denoisePanel_ = nullptr;
    std::optional<scene::Denoising> denoise_;         // the choice (nullopt: off)
    std::optional<scene::Denoising> pendingDenoise_;  // for the volume being opened
    std::shared_ptr<const Volume> filtered_;          // shown instead of volume_ when set
    scene::Denoising filteredWith_;
    std::uint64_t denoiseGeneration_ = 0;  // the request in progress (0: none)
    QElapsedTimer denoiseTimer_;
    std::uint64_t nextMeasurementId_ = 0;
    std::unique_ptr<RoiStatsWorker> roiWorker_;  // started for the first large ROI
    // The crop box in the views and the undo history (viewer_crop.cpp, viewer_undo.cpp).
    CropOverlay* cropOverlay_ = nullptr;
    UndoStack undo_;
    QAction* undoAction_ = nullptr;
    QAction* redoAction_ = nullptr;
    QTimer* undoTimer_ = nullptr;
    bool restoringUndo_ = false;
    bool mouseDownIn3d_ = false;               // a drag in the 3D view records at its release
    bool windowDragInSlice_ = false;           // so does a right-drag (window/level) in a slice
    std::unique_ptr<DenoiseWorker> denoiser_;  // last: stopped first
};

}  // namespace lucent::viewer
