#include "viewer_window.h"

#include <lucent/io/file_util.h>
#include <lucent/io/open.h>
#include <lucent/io/output_guard.h>
#include <lucent/scene/scene_file.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_writers.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/modality_guess.h>

#include <QApplication>
#include <QBuffer>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QKeyEvent>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QScrollArea>
#include <QStatusBar>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "oblique_mpr.h"
#include "wheel_guard.h"

namespace lucent::viewer {

namespace {

// A standard view's toolbar letter: the first of its name ("A" for anterior).
QString viewLetter(render::StandardView view) {
    return QString(render::toString(view)).left(1).toUpper();
}

}  // namespace

ViewerWindow::ViewerWindow(QWidget* parent) : QMainWindow(parent) {
    setWindowTitle("Lucent");

    buildFlyMode();
    auto* central = new QWidget(this);
    auto* outer = new QHBoxLayout(central);
    outer->setContentsMargins(2, 2, 2, 2);
    outer->addLayout(buildViewGrid(central), 1);
    outer->addWidget(buildSideColumn(central));
    setCentralWidget(central);
    connectSideColumn();
    connectViews();
    buildMenus();
    buildCropBox();  // viewer_crop.cpp
    buildUndo();     // viewer_undo.cpp

    progress_ = new QProgressBar(this);
    progress_->setRange(0, 100);
    progress_->setMaximumWidth(200);
    progress_->hide();
    statusBar()->addPermanentWidget(progress_);
    setAcceptDrops(true);

    statusBar()->showMessage("File > Open to load a volume");
    resize(1200, 850);
}

// The 2x2 grid (3D view with its toolbar, axial, coronal, sagittal) under the warning bar.
QLayout* ViewerWindow::buildViewGrid(QWidget* central) {
    auto* gridHost = new QWidget(central);
    auto* grid = new QGridLayout(gridHost);
    grid_ = grid;
    grid->setContentsMargins(0, 0, 0, 0);
    grid->setSpacing(2);
    // The 3D cell: a row of small buttons (standard views, reset, maximise) over the view.
    renderHost_ = new QWidget(gridHost);
    auto* renderColumn = new QVBoxLayout(renderHost_);
    renderColumn->setContentsMargins(0, 0, 0, 0);
    renderColumn->setSpacing(0);
    auto* viewBar = new QHBoxLayout();
    viewBar->setContentsMargins(0, 0, 0, 0);
    viewBar->setSpacing(1);
    const auto addToolButton = [&](const QString& text, const QString& tip) {
        auto* b = new QToolButton(renderHost_);
        b->setText(text);
        b->setToolTip(tip);
        b->setFocusPolicy(Qt::NoFocus);
        b->setAutoRaise(true);
        viewBar->addWidget(b);
        return b;
    };
    for (const auto v : render::kStandardViews) {
        auto* b = addToolButton(viewLetter(v), QString("%1 view").arg(render::toString(v)));
        const std::string view = render::toString(v);
        QObject::connect(b, &QToolButton::clicked, this, [this, view] { setStandardView(view); });
        viewButtons_.emplace_back(view, b);
    }
    viewBar->addSpacing(6);
    auto* resetButton = addToolButton(
        "Reset", "reset the 3D view's orbit, zoom and pan (or double-click the view)");
    viewBar->addStretch(1);
    auto* maxButton = addToolButton("Maximise", "maximise the 3D view / restore the grid (F11)");
    render_ = new RenderView(renderHost_);
    renderColumn->addLayout(viewBar);
    renderColumn->addWidget(render_, 1);
    QObject::connect(resetButton, &QToolButton::clicked, this, [this] {
        endFly(true);
        render_->resetView();
    });
    QObject::connect(maxButton, &QToolButton::clicked, this, [this] { toggleMaximised(render_); });
    axial_ = new SliceView(mpr::Orientation::Axial, gridHost);
    coronal_ = new SliceView(mpr::Orientation::Coronal, gridHost);
    sagittal_ = new SliceView(mpr::Orientation::Sagittal, gridHost);
    grid->addWidget(renderHost_, 0, 0);
    grid->addWidget(axial_, 0, 1);
    grid->addWidget(coronal_, 1, 0);
    grid->addWidget(sagittal_, 1, 1);
    grid->setRowStretch(0, 1);
    grid->setRowStretch(1, 1);
    grid->setColumnStretch(0, 1);
    grid->setColumnStretch(1, 1);
    // The warning bar (reader warnings, "Edit geometry...") over the grid.
    buildWarningBar();
    auto* gridColumn = new QVBoxLayout();
    gridColumn->setContentsMargins(0, 0, 0, 0);
    gridColumn->setSpacing(2);
    gridColumn->addWidget(warningBar_);
    gridColumn->addWidget(gridHost, 1);
    return gridColumn;
}

QWidget* ViewerWindow::buildSideColumn(QWidget* central) {
    // The side column, scrollable: the slice window, the standard view, the frame time and the
    // volume, then the appearance panel (preset, transfer-function editor, shading, crop, ...).
    auto* side = new QScrollArea(central);
    side->setWidgetResizable(true);
    side->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    side->setFrameShape(QFrame::NoFrame);
    auto* sideContent = new QWidget(side);
    auto* sideLayout = new QVBoxLayout(sideContent);
    sideLayout->setContentsMargins(0, 0, 4, 0);
    auto* viewGroup = new QGroupBox("View", sideContent);
    auto* form = new QFormLayout(viewGroup);
    windowBox_ = new QComboBox(viewGroup);
    windowBox_->addItem("default", QString());
    for (const auto& p : mpr::windowPresets()) {
        windowBox_->addItem(
            QString("%1 (W%2 L%3)").arg(p.name).arg(p.windowLevel.window).arg(p.windowLevel.level),
            QString(p.name));
    }
    windowBox_->addItem("custom", QString("custom"));  // after a right-drag or typed numbers
    windowBox_->setToolTip("the slice views' window/level (right-drag in a slice view changes it)");
    // The numbers of the window/level in use; typing them sets a custom window.
    auto* windowRow = new QWidget(viewGroup);
    auto* windowRowLayout = new QHBoxLayout(windowRow);
    windowRowLayout->setContentsMargins(0, 0, 0, 0);
    windowSpin_ = new QDoubleSpinBox(windowRow);
    levelSpin_ = new QDoubleSpinBox(windowRow);
    windowSpin_->setRange(1e-3, 1e7);
    levelSpin_->setRange(-1e7, 1e7);
    for (auto* spin : {windowSpin_, levelSpin_}) {
        spin->setKeyboardTracking(false);  // applied on Enter or when focus leaves
        spin->setDecimals(0);
        windowRowLayout->addWidget(spin, 1);
    }
    windowSpin_->setPrefix("W ");
    levelSpin_->setPrefix("L ");
    viewBox_ = new QComboBox(viewGroup);
    for (const auto v : render::kStandardViews)
        viewBox_->addItem(render::toString(v), QString(render::toString(v)));
    viewBox_->addItem("custom", QString("custom"));  // after an orbit or a scene's own camera
    auto* reset = new QPushButton("Reset 3D view", viewGroup);
    frameLabel_ = new QLabel("-", viewGroup);
    frameLabel_->setWordWrap(true);
    infoLabel_ = new QLabel("no volume", viewGroup);
    infoLabel_->setWordWrap(true);
    for (QComboBox* box :
         {windowBox_, viewBox_}) {  // the column is narrow: no growing to the items
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(8);
    }
    // A long file name must not widen the column (the label clips it).
    infoLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    form->addRow("W/L", windowBox_);
    form->addRow(windowRow);
    form->addRow("View", viewBox_);
    form->addRow(reset);
    // Fly mode's toggle here, not over the 3D view: that row is as wide as a grid column allows.
    auto* flyButton = new QToolButton(viewGroup);
    flyButton->setDefaultAction(flyAction_);
    flyButton->setFocusPolicy(Qt::NoFocus);
    flyButton->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    form->addRow(flyButton);
    form->addRow("Frame", frameLabel_);
    form->addRow(infoLabel_);
    panel_ = new AppearancePanel(sideContent);
    presetBox_ = panel_->presetBox();
    modeBox_ = panel_->modeBox();
    layersPanel_ = new LayersPanel(sideContent);
    sideLayout->addWidget(viewGroup);
    sideLayout->addWidget(buildSlicePanel(sideContent));
    sideLayout->addWidget(buildMeasurePanel(sideContent));
    sideLayout->addWidget(buildDenoisePanel(sideContent));  // on the volume, before its layers
    sideLayout->addWidget(layersPanel_);
    sideLayout->addWidget(panel_);
    side->setWidget(sideContent);
    // At least 250 px, and wide enough for the widest control beside the vertical scroll bar
    // (which the column, taller than most windows, shows): nothing is cut off at the right.
    const int scrollBar = side->style()->pixelMetric(QStyle::PM_ScrollBarExtent);
    side->setFixedWidth(std::max(250, sideContent->minimumSizeHint().width() + scrollBar));
    guardWheel(sideContent);  // the wheel over an unfocused control scrolls the column
    QObject::connect(reset, &QPushButton::clicked, this, [this] {
        endFly(true);
        render_->resetView();
    });
    return side;
}

void ViewerWindow::connectSideColumn() {
    layersPanel_->onChanged = [this] {
        layersPanel_->applyTo(layers_);
        for (auto* v : {axial_, coronal_, sagittal_}) v->setLayers(layers_);  // recomposed only
        showLayersIn3d();
    };
    layersPanel_->onRemoveSegmentation = [this](int index) { removeSegmentation(index); };
    // Every change in the appearance panel goes into the 3D view's options (coarse while a
    // control is dragged).
    panel_->onChanged = [this](bool full) {
        render::RenderOptions o = render_->baseOptions();
        panel_->applyTo(o);
        render_->setBaseOptions(o, full);
        noteOverlayMode();
    };
    // Choosing an entry applies it, also when it is the one shown (after a drag it is "custom").
    const auto applyWindowEntry = [this](int i) {
        const auto name = windowBox_->itemData(i).toString().toStdString();
        if (name == "custom")
            return;  // keeps the window in use
        const auto wl = name.empty() ? std::optional(defaultWindow_) : mpr::windowPreset(name);
        if (wl)
            setWindowLevel(*wl, false);
    };
    QObject::connect(windowBox_, &QComboBox::currentIndexChanged, this, applyWindowEntry);
    QObject::connect(windowBox_, &QComboBox::activated, this, applyWindowEntry);
    for (auto* spin : {windowSpin_, levelSpin_}) {
        QObject::connect(spin, &QDoubleSpinBox::valueChanged, this, [this] {
            setWindowLevel({windowSpin_->value(), levelSpin_->value()}, true);
        });
    }
    QObject::connect(viewBox_, &QComboBox::currentIndexChanged, this, [this](int i) {
        if (viewBox_->itemData(i).toString() == "custom") {  // shows the camera, sets nothing
            updateViewBox();
            return;
        }
        const auto view =
            render::standardViewFromString(viewBox_->itemData(i).toString().toStdString());
        if (!view)
            return;
        endFly(true);
        render::RenderOptions o = render_->baseOptions();
        o.view = *view;
        o.camera.reset();  // a standard view replaces a scene file's explicit camera
        o.azimuthDeg = o.elevationDeg = o.rollDeg = 0;
        render_->setBaseOptions(o);
        render_->resetView();
    });
}

void ViewerWindow::connectViews() {
    for (auto* v : {axial_, coronal_, sagittal_}) {
        v->onCrosshairChanged = [this](const Vec3d& p) { setCrosshair(p); };
        v->onWindowLevelChanged = [this](const mpr::WindowLevel& wl) {
            setWindowLevel(wl, true);
            statusBar()->showMessage(
                QString("W %1  L %2").arg(wl.window, 0, 'f', 0).arg(wl.level, 0, 'f', 0));
        };
        v->onDoubleClick = [this, v] { toggleMaximised(v); };
        v->onHover = [this](const QString& text) {
            if (text.isEmpty())
                statusBar()->clearMessage();
            else
                statusBar()->showMessage(text);
        };
    }
    // The frame label changes at most 4 times a second while coarse frames stream in: each new
    // text relayouts the side column (up to 17 ms of UI thread in --bench-interact).
    auto labelTimer = std::make_shared<QElapsedTimer>();
    render_->onViewChanged = [this] { updateViewBox(); };
    render_->onFrame = [this, labelTimer](bool full) {
        if (!full && labelTimer->isValid() && labelTimer->elapsed() < 250)
            return;
        labelTimer->start();
        frameLabel_->setText(QString("%1 ms render\n%2 ms to screen%3")
                                 .arg(render_->lastFrameMs(), 0, 'f', 0)
                                 .arg(render_->lastLatencyMs(), 0, 'f', 0)
                                 .arg(full ? "" : " (coarse)"));
        // The 3D view shows a render error itself; no message box per frame.
        if (!render_->lastError().empty())
            statusBar()->showMessage(QString::fromStdString(render_->lastError()));
    };
}

void ViewerWindow::buildMenus() {
    auto* file = menuBar()->addMenu("&File");
    file->addAction("&Open file...", QKeySequence::Open, this, [this] { openDialog(false); });
    file->addAction("Open &folder...", this, [this] { openDialog(true); });
    file->addAction("&Browse DICOM folder...", this, [this] { browseDicomDialog(); });
    buildRecentMenu(file);
    // File > Open reads a DICOM file with the rest of its series; this reads the file alone.
    file->addAction("Open single &DICOM file (not its series)...", this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, "Open one DICOM file");
        io::ReadOptions options;
        options.singleFile = true;
        if (!path.isEmpty())
            openPathAsync(path.toStdString(), options);
    });
    file->addAction("Open se&gmentation (adds a layer)...", this,
                    [this] { openLayerDialog(true); });
    file->addAction("&Remove the picked segmentation", this, [this] {
        if (!removeSegmentation(layersPanel_->pickedSegmentation()))
            statusBar()->showMessage("no segmentation to remove", 4000);
    });
    file->addAction("Open o&verlay...", this, [this] { openLayerDialog(false); });
    file->addAction("Edit image-stack &geometry...", this, [this] { editGeometryDialog(); });
    file->addAction("Save &screenshot of the window...", this,
                    [this] { saveScreenshotDialog(Screenshot::Window); });
    file->addAction("Quick screenshot (to the screenshot folder)", QKeySequence(Qt::Key_F12), this,
                    [this] { quickScreenshotAction(); });
    file->addAction("Save 3D &view image...", this,
                    [this] { saveScreenshotDialog(Screenshot::View3d); });
    file->addAction("Save scen&e...", this, [this] {
        const QString path =
            QFileDialog::getSaveFileName(this, "Save scene", "scene.json", "Scene (*.json)");
        if (path.isEmpty())
            return;
        if (auto saved = saveScene(path.toStdString()); !saved)
            showError(saved.error().describe());
    });
    file->addAction("&Load scene...", this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, "Load scene", {}, "Scene (*.json)");
        if (path.isEmpty())
            return;
        if (auto done = loadScene(path.toStdString()); !done)
            showError(done.error().describe());
    });
    file->addAction("Export isosurface &mesh...", this, [this] { exportMeshDialog(); });
    file->addSeparator();
    file->addAction("&Quit", QKeySequence::Quit, this, [this] { close(); });

    auto* viewMenu = menuBar()->addMenu("&View");
    const std::pair<const char*, QWidget*> maximisable[] = {
        {"&3D", render_}, {"&Axial", axial_}, {"&Coronal", coronal_}, {"&Sagittal", sagittal_}};
    for (const auto& [label, w] : maximisable) {
        viewMenu->addAction(QString("Maximise %1 view").arg(label), this,
                            [this, w = w] { toggleMaximised(w); });
    }
    viewMenu->addAction("&Restore the grid", this, [this] { toggleMaximised(nullptr); });
    buildObliqueMpr(viewMenu);
    buildPresetGallery(viewMenu);
    viewMenu->addSeparator();
    auto* standardMenu = viewMenu->addMenu("S&tandard 3D view");
    for (const auto v : render::kStandardViews) {
        const std::string view = render::toString(v);
        standardMenu->addAction(QString(render::toString(v)), this,
                                [this, view] { setStandardView(view); });
    }
    viewMenu->addAction(flyAction_);
    buildLayoutMenu(viewMenu);
    buildHelpMenu();
    // F11 maximises / restores the view with the keyboard focus (the views take focus on click).
    for (QWidget* w : std::initializer_list<QWidget*>{render_, axial_, coronal_, sagittal_}) {
        w->installEventFilter(this);
    }
}

ViewerWindow::~ViewerWindow() {
    denoiser_.reset();             // stops the filter before the window it reports to goes
    loadGeneration_.fetch_add(1);  // the loader's progress callback then cancels
    if (loader_.joinable())
        loader_.join();
    exportGeneration_.fetch_add(1);
    if (exporter_.joinable())
        exporter_.join();
    segmentationGeneration_.fetch_add(1);
    overlayGeneration_.fetch_add(1);
    for (std::thread* t : {&segmentationLoader_, &overlayLoader_}) {
        if (t->joinable())
            t->join();
    }
}

bool ViewerWindow::eventFilter(QObject* watched, QEvent* event) {
    if (flyEvent(watched, event))
        return true;
    if (event->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(event)->key() == Qt::Key_F11 &&
        static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier) {
        for (QWidget* w : std::initializer_list<QWidget*>{render_, axial_, coronal_, sagittal_}) {
            if (watched == w) {
                toggleMaximised(w);
                return true;
            }
        }
    }
    return QMainWindow::eventFilter(watched, event);
}

void ViewerWindow::setStandardView(const std::string& view) {
    const auto standard = render::standardViewFromString(view);
    if (!standard)
        return;
    endFly(true);
    render::RenderOptions o = render_->baseOptions();
    o.view = *standard;
    o.camera.reset();  // a standard view replaces a scene file's explicit camera
    o.azimuthDeg = o.elevationDeg = o.rollDeg = 0;
    render_->setBaseOptions(o);
    render_->resetView();
    if (viewBox_) {  // keep the side panel's picker (if any) showing the same view
        const int i = viewBox_->findData(QString::fromStdString(view));
        if (i >= 0) {
            const QSignalBlocker block(viewBox_);
            viewBox_->setCurrentIndex(i);
        }
    }
}

QAbstractButton* ViewerWindow::standardViewButton(const std::string& view) const {
    for (const auto& [name, button] : viewButtons_) {
        if (name == view)
            return button;
    }
    return nullptr;
}

double ViewerWindow::defaultIsoValue() const {
    const render::RenderOptions o = render_->baseOptions();
    if (!o.isoValues.empty())
        return *std::max_element(o.isoValues.begin(), o.isoValues.end());
    if (!volume_)
        return 0;
    if (auto setup = render::buildScene(volume_, render_->currentOptions())) {
        const auto& surfaces = setup->scene.isosurfaces.empty()
                                   ? setup->scene.appearance.isosurfaces
                                   : setup->scene.isosurfaces;
        // The opaque surface (the bone of the CT presets), the highest value among equals.
        const transfer::IsoSurfaceStyle* best = nullptr;
        for (const auto& s : surfaces) {
            if (!best || s.opacity > best->opacity ||
                (s.opacity == best->opacity && s.value > best->value))
                best = &s;
        }
        if (best)
            return best->value;
    }
    const ValueRange range = volume_->range();
    return (range.min + range.max) / 2;
}

void ViewerWindow::openPathAsync(const std::filesystem::path& path) {
    openPathAsync(path, io::ReadOptions{});
}

void ViewerWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls())
        event->acceptProposedAction();
}

void ViewerWindow::dropEvent(QDropEvent* event) {
    const auto urls = event->mimeData()->urls();
    if (!urls.isEmpty() && urls.front().isLocalFile()) {
        openPathAsync(urls.front().toLocalFile().toStdString());
        event->acceptProposedAction();
    }
}

bool ViewerWindow::openPath(const std::filesystem::path& path) {
    return openPath(path, io::ReadOptions{});
}

bool ViewerWindow::openPath(const std::filesystem::path& path, io::ReadOptions options) {
    const std::uint64_t gen = loadGeneration_.fetch_add(1) + 1;  // supersedes a background load
    statusBar()->showMessage(QString("loading %1 ...").arg(QString::fromStdString(path.string())));
    QApplication::setOverrideCursor(Qt::WaitCursor);
    auto warnings = std::make_shared<std::vector<std::string>>();
    auto volume = io::open(path, loaderOptions(options, gen, warnings));
    pendingWarnings_ = *warnings;
    pendingReadOptions_ = options;
    QApplication::restoreOverrideCursor();
    loading_ = false;
    progress_->hide();
    const bool ok = volume.has_value();
    loaded(path, std::move(volume));
    return ok;
}

void ViewerWindow::loaded(const std::filesystem::path& path, Result<Volume> result) {
    if (!result) {
        pendingOptions_.reset();  // they were for this volume
        pendingDenoise_.reset();
        pendingFly_.reset();
        pendingFlyPath_.reset();
        showError(result.error().describe());
        return;
    }
    lastError_.clear();
    auto volume = std::make_shared<const Volume>(std::move(result).value());
    const auto name = path.filename().empty() ? path.parent_path().filename() : path.filename();
    setVolume(std::move(volume), QString::fromStdString(name.string()), path.string());
    readOptions_ = pendingReadOptions_;  // what Save scene records, Edit geometry starts from
    readPath_ = path;
    recent_.add(QString::fromStdString(path.string()));
    rebuildRecentMenu();
    showWarnings(pendingWarnings_);
}

void ViewerWindow::setVolume(std::shared_ptr<const Volume> volume,
                             const QString& title,
                             const std::string& inputPath) {
    endFly(false);   // the eye and the preset belonged to the previous volume
    clearFlyPath();  // so did the fly-through
    resetDenoise();  // and the filter
    volume_ = std::move(volume);
    const ValueRange range = volume_->range();
    // Everything that belongs to a volume starts fresh for this one: the appearance panel
    // re-runs "automatic" (preset, mode, shift, crop), the slices get this volume's default
    // window, the 3D view its default camera. The user's choices stay: the layout, the
    // column, the render threads.
    panel_->setVolume(volume_);
    clearLayers();                 // the layers belong to the previous volume
    clearMeasurements();           // so do the measurements
    cinePlay_->setChecked(false);  // cine stops (the slab, a user's choice, stays)
    const ModalityGuess& modality = panel_->modalityGuess();
    defaultWindow_ = mpr::defaultWindowLevel(modality, range);
    for (auto* v : {axial_, coronal_, sagittal_}) v->setVolume(volume_, defaultWindow_);
    {
        const QSignalBlocker block(windowBox_);
        windowBox_->setCurrentIndex(0);  // "default"
    }
    // Whole numbers for HU and 8-bit data; decimals for small float ranges.
    const int decimals = range.max - range.min >= 100 ? 0 : range.max - range.min >= 1 ? 2 : 4;
    for (auto* spin : {windowSpin_, levelSpin_}) {
        const QSignalBlocker block(spin);
        spin->setDecimals(decimals);
        spin->setSingleStep(
            std::pow(10.0, -decimals) *
            (decimals == 0 ? std::max(1.0, std::round((range.max - range.min) / 200)) : 10));
    }
    showWindowLevel(defaultWindow_);
    panel_->setPlanesPoint(axial_->crosshair(), false);
    render_->setVolume(volume_);
    inputPath_ = inputPath;
    render::RenderOptions options;
    options.threads = render_->baseOptions().threads;
    panel_->applyTo(options);
    render_->setBaseOptions(options);
    render_->setMarker(axial_->crosshair());
    updateViewBox();
    const auto& d = volume_->dims();
    const auto& s = volume_->spacingMm();
    infoLabel_->setText(
        QString("%1\n%2 x %3 x %4 voxels\n%5 x %6 x %7 mm\n%8\n%9, range %10 .. %11")
            .arg(title)
            .arg(d.x)
            .arg(d.y)
            .arg(d.z)
            .arg(s.x, 0, 'g', 4)
            .arg(s.y, 0, 'g', 4)
            .arg(s.z, 0, 'g', 4)
            .arg(QString::fromStdString(modality.describe()))
            .arg(toString(volume_->type()))
            .arg(range.min, 0, 'g', 6)
            .arg(range.max, 0, 'g', 6));
    setWindowTitle(QString("Lucent - %1").arg(title));
    statusBar()->showMessage(QString("loaded %1").arg(title), 5000);
    refreshPresetGallery(false);  // the new volume's default camera
    if (pendingOptions_) {        // a scene's options given while this volume was loading
        const render::RenderOptions pending = std::move(*pendingOptions_);
        pendingOptions_.reset();
        setRenderOptions(pending);
    }
    startPendingLayers();  // a segmentation or overlay asked for while this volume was loading
    if (pendingMeasurements_) {  // a scene's, given while this volume was loading
        const auto pending = std::move(*pendingMeasurements_);
        pendingMeasurements_.reset();
        setMeasurements(pending);
    }
    if (pendingDenoise_) {  // --denoise or a scene's, given while this volume was loading
        const scene::Denoising pending = *pendingDenoise_;
        pendingDenoise_.reset();
        if (auto set = setDenoise(pending); !set)
            showError(set.error().describe());
    }
    if (pendingFly_) {  // --eye given while this volume was loading
        const auto [eye, lookAt] = *pendingFly_;
        pendingFly_.reset();
        if (auto started = startFly(eye, lookAt); !started)
            showError(started.error().describe());
    }
    if (pendingFlyPath_) {  // a scene's fly-through given while this volume was loading
        std::optional<scene::EndoscopyFly> pending = std::move(pendingFlyPath_);
        pendingFlyPath_.reset();
        if (auto set = setFlyPath(std::move(pending)); !set)
            showError(set.error().describe());
    }
    resetUndo();  // the history belongs to the previous volume
}

void ViewerWindow::setRenderOptions(const render::RenderOptions& options) {
    if (!volume_ || loading_) {
        // For the volume being opened: applied when it arrives (after its fresh start).
        pendingOptions_ = options;
        return;
    }
    endFly(false);                // the scene's camera replaces the eye
    panel_->setOptions(options);  // the panel shows the scene's appearance, crop, ...
    render_->setBaseOptions(options);
    render_->resetView();  // the scene's camera as saved, without the previous orbit
}

void ViewerWindow::showWindowLevel(const mpr::WindowLevel& wl) {
    const QSignalBlocker bw(windowSpin_), bl(levelSpin_);
    windowSpin_->setValue(wl.window);
    levelSpin_->setValue(wl.level);
}

void ViewerWindow::setWindowLevel(const mpr::WindowLevel& wl, bool custom) {
    if (!mpr::validate(wl))
        return;
    for (auto* v : {axial_, coronal_, sagittal_}) {
        if (v->windowLevel().window != wl.window || v->windowLevel().level != wl.level)
            v->setWindowLevel(wl);
    }
    showWindowLevel(wl);
    if (custom) {
        const QSignalBlocker block(windowBox_);
        windowBox_->setCurrentIndex(windowBox_->findData(QString("custom")));
    }
}

void ViewerWindow::updateViewBox() {
    // The standard view's name while the camera is that view (zoom and pan keep it); "custom"
    // once it is orbited or a scene gave its own camera.
    const render::RenderOptions& o = render_->baseOptions();
    const bool standard = !fly_ && !o.camera && o.azimuthDeg == 0 && o.elevationDeg == 0 &&
                          o.rollDeg == 0 && render_->azimuthDeg() == 0 &&
                          render_->elevationDeg() == 0;
    const int i =
        viewBox_->findData(standard ? QString(render::toString(o.view)) : QString("custom"));
    const QSignalBlocker block(viewBox_);
    viewBox_->setCurrentIndex(i >= 0 ? i : viewBox_->findData(QString("custom")));
}

Result<void> ViewerWindow::saveScene(const std::filesystem::path& path) const {
    if (!volume_)
        return makeError(ErrorCode::InvalidArgument, "no volume is loaded", path);
    // The input as read (its series, spacing, ...) and the 3D view's options as displayed.
    scene::SceneFile file{
        inputPath_, readOptions_, render_->currentOptions(), {}, {}, {}, {}, {}, {}, {}};
    recordLayers(file);
    for (const auto& m : measurements_) file.measurements.push_back(m.measurement);
    file.denoise = denoise_;
    file.endoscopyFly = flyPath_;  // as loaded: `render --scene` flies it again
    if (!isIdentity(axial_->rotation()))
        file.sliceRotation = axial_->rotation();  // the oblique MPR (the three views share it)
    LUCENT_ASSIGN_OR_RETURN(const auto setup, render::buildScene(volume_, file.render));
    LUCENT_TRY(io::checkOutputs({file.inputPath}, {{path}}));
    return scene::saveSceneFile(path, file, setup);
}

Result<void> ViewerWindow::loadScene(const std::filesystem::path& path) {
    LUCENT_ASSIGN_OR_RETURN(const scene::SceneFile file, scene::loadSceneFile(path));
    // The input as the scene read it: its series, spacing, stack orientation, raw settings.
    if (!file.inputPath.empty() &&
        (!volume_ || file.inputPath != inputPath_ ||
         !scene::sameRecordedReadOptions(file.readOptions, readOptions_))) {
        if (!openPath(file.inputPath, file.readOptions))
            return makeError(ErrorCode::NotFound, lastError_, path);
    }
    if (!volume_)
        return makeError(ErrorCode::InvalidArgument,
                         "the scene names no input and no volume is loaded", path);
    setRenderOptions(file.render);
    // The scene's layers replace those shown (a scene is the whole state of the study).
    clearLayers();
    if (!openSceneLayers(file, false))
        return makeError(ErrorCode::NotFound, lastError_, path);
    LUCENT_TRY(setDenoise(file.denoise));  // off when the scene has none
    setMeasurements(file.measurements);    // the scene's replace those shown
    // The scene's oblique planes, or the standard ones (a scene is the whole state).
    for (auto* v : {axial_, coronal_, sagittal_})
        v->setRotation(file.sliceRotation.value_or(Mat3::identity()));
    noteCropOnTiltedSlices();
    // Last: fly mode at its first frame over the scene's camera (none: the path is dropped).
    return setFlyPath(file.endoscopyFly);
}

QWidget* ViewerWindow::gridCell(QWidget* view) const {
    return view == render_ ? renderHost_ : view;
}

void ViewerWindow::setCrosshair(const Vec3d& pointMm) {
    if (fly_) {  // the crosshair is the eye: a click or scroll in a slice view moves it
        flyTo(pointMm);
        return;
    }
    for (auto* v : {axial_, coronal_, sagittal_}) v->setCrosshair(pointMm);
    render_->setMarker(pointMm);
    panel_->setPlanesPoint(pointMm);  // the planes in 3D follow the crosshair
}

void ViewerWindow::showError(const std::string& message) {
    lastError_ = message;
    statusBar()->showMessage(QString::fromStdString(message));
    if (errorDialogs_) {
        auto* box = new QMessageBox(QMessageBox::Warning, "Lucent", QString::fromStdString(message),
                                    QMessageBox::Ok, this);
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    }
}

void ViewerWindow::openDialog(bool folder) {
    const QString path =
        folder ? QFileDialog::getExistingDirectory(this, "Open folder (DICOM series, image stack)")
               : QFileDialog::getOpenFileName(this, "Open volume");
    if (!path.isEmpty())
        openPathAsync(path.toStdString());
}

Result<void> ViewerWindow::saveScreenshot(const std::filesystem::path& path, Screenshot what) {
    const QImage image = what == Screenshot::Window ? grab().toImage() : render_->image();
    if (image.isNull())
        return makeError(ErrorCode::InvalidArgument, "there is no 3D frame to save yet");
    LUCENT_TRY(io::checkOutputExtension(path, {".png"}, "PNG"));
    LUCENT_TRY(io::checkOutputs({inputPath_}, {{path}}));
    // Encoded in memory, written by io::AtomicFile: devices and FIFOs are not replaced and a
    // full disk is reported.
    QByteArray png;
    QBuffer buffer(&png);
    if (!buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG")) {
        return makeError(ErrorCode::Internal, "cannot encode the PNG", path);
    }
    return io::writeFileAtomically(
        path, std::as_bytes(std::span(png.constData(), std::size_t(png.size()))));
}

void ViewerWindow::saveScreenshotDialog(Screenshot what) {
    const QString path = QFileDialog::getSaveFileName(
        this, what == Screenshot::Window ? "Save screenshot" : "Save 3D view image", "lucent.png",
        "PNG (*.png)");
    if (path.isEmpty())
        return;
    if (auto saved = saveScreenshot(path.toStdString(), what); !saved)
        showError(saved.error().describe());
}

}  // namespace lucent::viewer
