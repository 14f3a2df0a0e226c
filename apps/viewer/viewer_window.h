// ViewerWindow: the main window. A 2x2 grid (3D, axial, coronal, sagittal), a side panel with
// the appearance preset, render mode and slice window, File > Open (file or folder) and a
// status bar with the position and voxel value under the cursor.
#pragma once

#include <QComboBox>
#include <QLabel>
#include <QMainWindow>
#include <QProgressBar>

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <thread>

#include <lucent/io/dicom.h>
#include <lucent/render/render_options.h>
#include <lucent/volume/volume.h>

#include "render_view.h"
#include "slice_view.h"

namespace lucent::viewer {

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
    using SeriesChooser =
        std::function<std::optional<std::string>(const std::vector<io::DicomSeriesSummary>&)>;
    void setSeriesChooser(SeriesChooser chooser) { chooseSeries_ = std::move(chooser); }
    // The interactive chooser: a list of description, modality, images and size.
    static SeriesChooser dialogSeriesChooser(QWidget* parent);
    bool loading() const { return loading_; }
    void setVolume(std::shared_ptr<const Volume> volume, const QString& title);
    std::shared_ptr<const Volume> volume() const { return volume_; }
    // Options for the 3D view (from a scene file); keeps the panel's choices in sync.
    void setRenderOptions(const render::RenderOptions& options);

    // Scene files: the same JSON `lucent render --scene` reads (input path, appearance, the
    // camera as displayed, size = the 3D view's). Loading opens the scene's input when it
    // differs from the current one, then resets the orbit to the scene's camera.
    Result<void> saveScene(const std::filesystem::path& path) const;
    Result<void> loadScene(const std::filesystem::path& path);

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

protected:
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void showError(const std::string& message);
    void setCrosshair(const Vec3d& pointMm);
    void openDialog(bool folder);
    void saveScreenshotDialog();
    void loaded(const std::filesystem::path& path, Result<Volume> volume);
    void toggleMaximised(QWidget* view);

    RenderView* render_ = nullptr;
    SliceView* axial_ = nullptr;
    SliceView* coronal_ = nullptr;
    SliceView* sagittal_ = nullptr;
    QComboBox* presetBox_ = nullptr;
    QComboBox* modeBox_ = nullptr;
    QComboBox* windowBox_ = nullptr;
    QComboBox* viewBox_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QWidget* maximised_ = nullptr;
    QLabel* frameLabel_ = nullptr;
    QLabel* infoLabel_ = nullptr;
    std::shared_ptr<const Volume> volume_;
    mpr::WindowLevel defaultWindow_;
    std::string lastError_;
    bool errorDialogs_ = true;
    bool loading_ = false;
    std::atomic<std::uint64_t> loadGeneration_{0};
    std::thread loader_;
    SeriesChooser chooseSeries_;
};

}  // namespace lucent::viewer
