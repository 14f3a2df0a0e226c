#include "appearance_panel.h"

#include <lucent/transfer/presets.h>

#include <QColorDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "crop_box.h"

namespace lucent::viewer {

namespace {
const char* const kLightingNames[] = {"Ambient", "Diffuse", "Specular", "Sp. power"};
const char* const kAxisNames[] = {"x", "y", "z"};
constexpr int kQualitySteps = 8;
constexpr int kQualityDefault = 4;
constexpr int kIsoSteps = 1000;

QSlider* makeSlider(QWidget* parent, int lower, int upper) {
    auto* s = new QSlider(Qt::Horizontal, parent);
    s->setRange(lower, upper);
    return s;
}

QLabel* valueLabel(QWidget* parent, int width = 40) {
    auto* l = new QLabel(parent);
    l->setMinimumWidth(width);
    l->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return l;
}

QWidget* sliderRow(QWidget* parent, QSlider* slider, QLabel* label) {
    auto* row = new QWidget(parent);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(slider, 1);
    h->addWidget(label);
    return row;
}

// Ambient, diffuse and specular are 0..1 in hundredths; the specular power is 1..128.
double lightingValue(int which, int position) {
    return which == 3 ? double(position) : position / 100.0;
}
int lightingPosition(int which, double value) {
    return int(std::lround(which == 3 ? value : value * 100.0));
}
double shadingTerm(const transfer::Shading& s, int which) {
    switch (which) {
        case 0:
            return s.ambient;
        case 1:
            return s.diffuse;
        case 2:
            return s.specular;
        default:
            return s.specularPower;
    }
}

QColor toQColor(const std::array<double, 3>& rgb) {
    return QColor::fromRgbF(float(std::clamp(rgb[0], 0.0, 1.0)),
                            float(std::clamp(rgb[1], 0.0, 1.0)),
                            float(std::clamp(rgb[2], 0.0, 1.0)));
}

void setSwatch(QPushButton* button, const QColor& c) {
    button->setStyleSheet(
        QString("QPushButton { background-color: %1; border: 1px solid #444; min-height: 18px; }")
            .arg(c.name()));
}

// On a slider: the change while it is dragged is coarse, the release and any other change full.
template <class F>
void connectSlider(QSlider* slider,
                   QObject* context,
                   F onValue,
                   std::function<void(bool)> changed) {
    QObject::connect(slider, &QSlider::valueChanged, context, [slider, onValue, changed](int v) {
        if (onValue(v))
            changed(!slider->isSliderDown());
    });
    QObject::connect(slider, &QSlider::sliderReleased, context, [changed] { changed(true); });
}
}  // namespace

AppearancePanel::AppearancePanel(QWidget* parent) : QWidget(parent) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    buildLookControls(outer);
    buildTfControls(outer);
    buildIsoControls(outer);
    buildShadingControls(outer);
    buildQualityControls(outer);
    outer->addStretch(1);
    pickColor = [this](const QColor& initial) -> std::optional<QColor> {
        const QColor c = QColorDialog::getColor(initial, this, "Isosurface colour");
        if (!c.isValid())
            return std::nullopt;
        return c;
    };

    connectLookControls();
    connectIsoControls();
    connectShadingAndQuality();
    connectCropAndPlanes();
    syncWidgets();
}

void AppearancePanel::buildLookControls(QVBoxLayout* outer) {
    // ---- preset, mode, shift
    auto* look = new QGroupBox("Appearance", this);
    auto* lookForm = new QFormLayout(look);
    presetBox_ = new QComboBox(look);
    presetBox_->addItem("automatic", QString());
    for (const auto& name : transfer::presetNames()) {
        presetBox_->addItem(QString::fromStdString(name), QString::fromStdString(name));
    }
    modeBox_ = new QComboBox(look);
    modeBox_->addItem("preset default", QString());
    for (const auto m : render::kRenderModes)
        modeBox_->addItem(render::toString(m), QString(render::toString(m)));
    shiftBox_ = new QDoubleSpinBox(look);
    shiftBox_->setRange(-5000, 5000);
    shiftBox_->setSingleStep(10);
    shiftBox_->setKeyboardTracking(false);
    shiftBox_->setToolTip(
        "slides the preset's transfer function along the value axis (reloads the curves)");
    presetInfo_ = new QLabel(look);
    presetInfo_->setWordWrap(true);
    presetInfo_->setStyleSheet("color: gray;");
    for (QComboBox* box : {presetBox_, modeBox_}) {  // a narrow column: no growing to the items
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(8);
    }
    lookForm->addRow("Preset", presetBox_);
    lookForm->addRow("Mode", modeBox_);
    lookForm->addRow("Shift", shiftBox_);
    lookForm->addRow(presetInfo_);
    outer->addWidget(look);
}

void AppearancePanel::buildTfControls(QVBoxLayout* outer) {
    // ---- transfer function editor
    auto* tf = new QGroupBox("Transfer function", this);
    auto* tfLayout = new QVBoxLayout(tf);
    editorFrame_ = new TfEditorFrame(tf);  // the editor, its numbers, Enlarge
    editor_ = editorFrame_->editor();
    resetCurves_ = new QPushButton("Reset curves to the preset", tf);
    resetCurves_->setToolTip("discard the edits: the preset's curves (shifted)");
    tfLayout->addWidget(editorFrame_);
    tfLayout->addWidget(resetCurves_);
    outer->addWidget(tf);
}

void AppearancePanel::buildIsoControls(QVBoxLayout* outer) {
    // ---- isosurfaces (isosurface mode only)
    auto* iso = new QGroupBox("Isosurfaces", this);
    isoGroup_ = iso;
    auto* isoForm = new QFormLayout(iso);
    isoBox_ = new QComboBox(iso);
    isoAdd_ = new QPushButton("+", iso);
    isoRemove_ = new QPushButton("-", iso);
    isoAdd_->setToolTip("add a surface");
    isoRemove_->setToolTip("remove this surface");
    for (auto* b : {isoAdd_, isoRemove_}) b->setFixedWidth(28);
    auto* isoPick = new QWidget(iso);
    auto* isoPickRow = new QHBoxLayout(isoPick);
    isoPickRow->setContentsMargins(0, 0, 0, 0);
    isoBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    isoBox_->setMinimumContentsLength(6);
    isoPickRow->addWidget(isoBox_, 1);
    isoPickRow->addWidget(isoAdd_);
    isoPickRow->addWidget(isoRemove_);
    isoValue_ = makeSlider(iso, 0, kIsoSteps);
    isoValueLabel_ = valueLabel(iso, 48);
    isoColor_ = new QPushButton(iso);
    isoColor_->setToolTip("the surface's colour");
    isoOpacity_ = makeSlider(iso, 0, 100);
    isoOpacityLabel_ = valueLabel(iso);
    isoForm->addRow("Surface", isoPick);
    isoForm->addRow("Value", sliderRow(iso, isoValue_, isoValueLabel_));
    isoForm->addRow("Colour", isoColor_);
    isoForm->addRow("Opacity", sliderRow(iso, isoOpacity_, isoOpacityLabel_));
    outer->addWidget(iso);
}

void AppearancePanel::buildShadingControls(QVBoxLayout* outer) {
    // ---- shading
    auto* shade = new QGroupBox("Shading", this);
    auto* shadeForm = new QFormLayout(shade);
    shadingBox_ = new QCheckBox("Shading on", shade);
    shadeForm->addRow(shadingBox_);
    for (int k = 0; k < 4; ++k) {
        lighting_[std::size_t(k)] = k == 3 ? makeSlider(shade, 1, 128) : makeSlider(shade, 0, 100);
        lightingLabel_[std::size_t(k)] = valueLabel(shade);
        shadeForm->addRow(kLightingNames[k], sliderRow(shade, lighting_[std::size_t(k)],
                                                       lightingLabel_[std::size_t(k)]));
    }
    outer->addWidget(shade);
}

void AppearancePanel::buildQualityControls(QVBoxLayout* outer) {
    // ---- quality, crop, planes
    auto* view = new QGroupBox("Quality and crop", this);
    auto* viewForm = new QFormLayout(view);
    quality_ = makeSlider(view, 0, kQualitySteps);
    quality_->setPageStep(1);
    quality_->setValue(kQualityDefault);
    quality_->setToolTip("sample distance along the rays: right is finer (slower)");
    qualityLabel_ = valueLabel(view, 70);
    viewForm->addRow("Quality", sliderRow(view, quality_, qualityLabel_));
    for (int a = 0; a < 3; ++a) {
        auto* cell = new QWidget(view);
        auto* g = new QGridLayout(cell);
        g->setContentsMargins(0, 0, 0, 0);
        g->setVerticalSpacing(0);
        crop_[std::size_t(2 * a)] = makeSlider(cell, 0, 0);
        crop_[std::size_t(2 * a + 1)] = makeSlider(cell, 0, 0);
        crop_[std::size_t(2 * a)]->setToolTip("the first voxel kept");
        crop_[std::size_t(2 * a + 1)]->setToolTip("the last voxel kept");
        cropLabel_[std::size_t(a)] = new QLabel(cell);
        cropLabel_[std::size_t(a)]->setStyleSheet("color: gray;");
        g->addWidget(crop_[std::size_t(2 * a)], 0, 0);
        g->addWidget(crop_[std::size_t(2 * a + 1)], 0, 1);
        g->addWidget(cropLabel_[std::size_t(a)], 1, 0, 1, 2);
        viewForm->addRow(QString("Crop %1").arg(kAxisNames[a]), cell);
    }
    auto* cropRow = new QWidget(view);
    auto* cropRowLayout = new QHBoxLayout(cropRow);
    cropRowLayout->setContentsMargins(0, 0, 0, 0);
    cropShown_ = new QCheckBox("Box in views", cropRow);
    cropShown_->setToolTip(
        "the crop box in the 3D view (drag the face handles) and on the slices (drag the edges)");
    cropReset_ = new QPushButton("Reset crop", cropRow);
    cropReset_->setToolTip("keep the whole volume");
    cropRowLayout->addWidget(cropShown_);
    cropRowLayout->addWidget(cropReset_);
    viewForm->addRow(cropRow);
    planesBox_ = new QCheckBox("Planes in 3D", view);
    planesBox_->setToolTip(
        "the axial, coronal and sagittal planes through the crosshair, drawn in "
        "the 3D view (composite and isosurface modes)");
    viewForm->addRow(planesBox_);
    outer->addWidget(view);
}

void AppearancePanel::connectLookControls() {
    // ---- behaviour
    QObject::connect(presetBox_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (updating_)
            return;
        reloadFromPreset();
        changed(true);
    });
    QObject::connect(shiftBox_, &QDoubleSpinBox::valueChanged, this, [this](double) {
        if (updating_)
            return;
        reloadFromPreset();
        changed(true);
    });
    QObject::connect(modeBox_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (updating_)
            return;
        updateEnabled();
        changed(true);
    });
    QObject::connect(resetCurves_, &QPushButton::clicked, this, [this] {
        reloadFromPreset();
        changed(true);
    });
    editor_->onChanged = [this](bool final) { editorChanged(final); };
}

void AppearancePanel::connectIsoControls() {
    const auto emitChanged = [this](bool full) { changed(full); };
    QObject::connect(isoBox_, &QComboBox::currentIndexChanged, this, [this](int) {
        if (!updating_)
            syncIsoWidgets();
    });
    connectSlider(
        isoValue_, this,
        [this](int v) {
            if (updating_)
                return false;
            editIso([this, v](transfer::IsoSurfaceStyle& s) { s.value = isoSliderValue(v); });
            return true;
        },
        emitChanged);
    connectSlider(
        isoOpacity_, this,
        [this](int v) {
            if (updating_)
                return false;
            editIso([v](transfer::IsoSurfaceStyle& s) { s.opacity = v / 100.0; });
            return true;
        },
        emitChanged);
    QObject::connect(isoColor_, &QPushButton::clicked, this, [this] {
        const int i = isoBox_->currentIndex();
        if (i < 0 || std::size_t(i) >= appearance_.isosurfaces.size() || !pickColor)
            return;
        if (auto c = pickColor(toQColor(appearance_.isosurfaces[std::size_t(i)].rgb))) {
            editIso([&](transfer::IsoSurfaceStyle& s) {
                s.rgb = {c->redF(), c->greenF(), c->blueF()};
            });
            changed(true);
        }
    });
    QObject::connect(isoAdd_, &QPushButton::clicked, this, [this] {
        if (!range_)
            return;
        transfer::IsoSurfaceStyle s;
        s.value = (range_->min + range_->max) / 2;
        s.rgb = appearance_.color.evaluate(s.value);
        s.opacity = 1;
        isoValues_.clear();
        appearance_.isosurfaces.push_back(s);
        edited_ = true;
        syncIsoWidgets();
        {
            const QSignalBlocker block(isoBox_);
            isoBox_->setCurrentIndex(isoBox_->count() - 1);
        }
        syncIsoWidgets();
        changed(true);
    });
    QObject::connect(isoRemove_, &QPushButton::clicked, this, [this] {
        const int i = isoBox_->currentIndex();
        if (i < 0 || appearance_.isosurfaces.size() <= 1)
            return;  // the mode needs a surface
        isoValues_.clear();
        appearance_.isosurfaces.erase(appearance_.isosurfaces.begin() + i);
        edited_ = true;
        syncIsoWidgets();
        changed(true);
    });
}

void AppearancePanel::connectShadingAndQuality() {
    const auto emitChanged = [this](bool full) { changed(full); };
    QObject::connect(shadingBox_, &QCheckBox::toggled, this, [this](bool on) {
        if (updating_)
            return;
        noShade_ = !on;
        if (on && !appearance_.shading.enabled) {  // a preset without shading: turn it on inline
            appearance_.shading.enabled = true;
            edited_ = true;
        }
        updateEnabled();
        changed(true);
    });
    for (int k = 0; k < 4; ++k) {
        connectSlider(
            lighting_[std::size_t(k)], this,
            [this, k](int v) {
                if (updating_)
                    return false;
                lightingOverride_[std::size_t(k)] = lightingValue(k, v);
                updateLabels();
                return true;
            },
            emitChanged);
    }
    connectSlider(
        quality_, this,
        [this](int v) {
            if (updating_)
                return false;
            sampleDistanceMm_ = v == kQualityDefault ? 0.0
                                                     : std::pow(2.0, (kQualityDefault - v) / 2.0) *
                                                           defaultSampleDistanceMm();
            updateLabels();
            return true;
        },
        emitChanged);
}

void AppearancePanel::connectCropAndPlanes() {
    const auto emitChanged = [this](bool full) { changed(full); };
    for (int a = 0; a < 3; ++a) {
        for (int end = 0; end < 2; ++end) {
            connectSlider(
                crop_[std::size_t(2 * a + end)], this,
                [this, a, end](int v) {
                    if (updating_ || !volume_)
                        return false;
                    QSlider* other = crop_[std::size_t(2 * a + 1 - end)];
                    if ((end == 0 && v > other->value()) || (end == 1 && v < other->value())) {
                        const QSignalBlocker block(other);  // the ends never cross
                        other->setValue(v);
                    }
                    render::CropBox box;
                    bool full = true;
                    for (int b = 0; b < 3; ++b) {
                        box.lower[b] = crop_[std::size_t(2 * b)]->value();
                        box.upper[b] = crop_[std::size_t(2 * b + 1)]->value();
                        full = full && box.lower[b] == 0 && box.upper[b] == volume_->dims()[b] - 1;
                    }
                    cropBox_ = full ? std::nullopt : std::optional(box);
                    updateLabels();
                    return true;
                },
                emitChanged);
        }
    }
    QObject::connect(cropReset_, &QPushButton::clicked, this,
                     [this] { setCrop(std::nullopt, true); });
    QObject::connect(planesBox_, &QCheckBox::toggled, this, [this](bool on) {
        if (updating_)
            return;
        planes_ = on;
        changed(true);
    });
}

void AppearancePanel::setCrop(const std::optional<render::CropBox>& box, bool full) {
    if (!volume_)
        return;
    cropBox_ = box ? normalizedCrop(*volume_, *box) : std::nullopt;
    syncCropSliders();  // only the crop's controls: this runs on every step of a handle drag
    updateLabels();
    changed(full);
}

AppearancePanel::~AppearancePanel() {
    histogramGeneration_.fetch_add(1);
    if (histogramThread_.joinable())
        histogramThread_.join();
}

void AppearancePanel::changed(bool full) {
    if (!updating_ && onChanged)
        onChanged(full);
}

void AppearancePanel::setVolume(std::shared_ptr<const Volume> volume) {
    volume_ = std::move(volume);
    range_ = volume_ ? std::optional(volume_->range()) : std::nullopt;
    guess_ = volume_ ? guessModality(*volume_, *range_) : ModalityGuess{};
    editor_->setHistogram(std::nullopt);
    if (volume_)
        startHistogram();
    updateCropRanges();
    if (optionsPending_) {
        // A scene's choices were set before its volume: resolve them for it.
        optionsPending_ = false;
        if (!edited_) {
            reloadFromPreset(true);
        } else if (appearance_.relativeToRange && range_) {
            appearance_ = appearance_.resolvedFor(*range_);
        }
    } else {
        // A new volume starts fresh: the previous one's preset, mode, shift, crop and scene
        // extras do not carry over ("automatic" is re-run for it).
        {
            const bool was = updating_;
            updating_ = true;
            presetBox_->setCurrentIndex(0);
            modeBox_->setCurrentIndex(0);
            shiftBox_->setValue(0);
            updating_ = was;
        }
        cropBox_.reset();
        sampleDistanceMm_ = 0;
        planesPoint_.reset();
        planesWindow_.reset();
        planesOnly_ = false;
        reloadFromPreset();
    }
    syncWidgets();
}

void AppearancePanel::startHistogram() {
    const std::uint64_t gen = histogramGeneration_.fetch_add(1) + 1;
    if (histogramThread_.joinable())
        histogramThread_.join();
    histogramThread_ = std::thread([this, gen, volume = volume_] {
        auto histogram = std::make_shared<Histogram>(volume->histogram(256));
        QMetaObject::invokeMethod(
            this,
            [this, gen, histogram] {
                if (gen == histogramGeneration_.load())
                    editor_->setHistogram(*histogram);
            },
            Qt::QueuedConnection);
    });
}

void AppearancePanel::reloadFromPreset(bool keepSceneChoices) {
    edited_ = false;
    if (!keepSceneChoices) {
        isoValues_.clear();
        lightingOverride_ = {};
        noShade_ = false;
    }
    if (!volume_ || !range_) {
        syncWidgets();
        return;
    }
    std::string name = presetBox_->currentData().toString().toStdString();
    if (name.empty())
        name = transfer::presetForModality(guess_.modality);
    auto preset = transfer::loadPreset(name);
    if (!preset) {
        presetError_ = preset.error().message;
        syncWidgets();
        return;
    }
    presetError_.clear();
    appearance_ = preset->resolvedFor(*range_);
    appearance_.shift(shiftBox_->value());
    syncWidgets();
}

void AppearancePanel::editorChanged(bool final) {
    appearance_.scalarOpacity = editor_->opacity();
    appearance_.color = editor_->color();
    if (!edited_) {
        edited_ = true;
        updatePresetInfo();  // once: a new text relayouts the column (not on every drag step)
    }
    changed(final);
}

void AppearancePanel::updatePresetInfo() {
    if (!presetError_.empty()) {
        presetInfo_->setText(QString::fromStdString(presetError_));
        return;
    }
    if (!volume_) {
        presetInfo_->clear();
        return;
    }
    // What is shown: the preset (for "automatic": the one picked, and the modality it was
    // picked for), the description of the appearance in use (a scene's inline one included).
    // Edited curves (a scene's inline appearance too) name the preset they came from.
    const std::string picked = transfer::presetForModality(guess_.modality);
    std::string name = presetBox_->currentData().toString().toStdString();
    const bool automatic = name.empty();
    if (automatic)
        name = picked;
    if (edited_ && !appearance_.name.empty())
        name = appearance_.name;
    QString text = QString("%1: %2").arg(QString::fromStdString(name),
                                         QString::fromStdString(appearance_.description));
    if (edited_)
        text += " (edited)";
    if (automatic && name == picked)
        text += QString("\nautomatic for %1").arg(QString::fromStdString(guess_.describe()));
    presetInfo_->setText(text);
}

void AppearancePanel::editIso(const std::function<void(transfer::IsoSurfaceStyle&)>& edit) {
    const int i = isoBox_->currentIndex();
    if (i < 0 || std::size_t(i) >= appearance_.isosurfaces.size())
        return;
    isoValues_.clear();
    edit(appearance_.isosurfaces[std::size_t(i)]);
    edited_ = true;
    const auto& s = appearance_.isosurfaces[std::size_t(i)];
    {
        const QSignalBlocker block(isoBox_);
        isoBox_->setItemText(i, QString("surface %1 at %2").arg(i + 1).arg(s.value, 0, 'g', 5));
    }
    setSwatch(isoColor_, toQColor(s.rgb));
    updateLabels();
}

void AppearancePanel::setOptions(const render::RenderOptions& o) {
    updating_ = true;
    const int p = presetBox_->findData(QString::fromStdString(o.preset));
    const int m = modeBox_->findData(o.mode ? QString(render::toString(*o.mode)) : QString());
    presetBox_->setCurrentIndex(p >= 0 ? p : 0);
    modeBox_->setCurrentIndex(m >= 0 ? m : 0);
    shiftBox_->setValue(o.appearance ? 0.0 : o.shiftHu);
    updating_ = false;
    edited_ = o.appearance.has_value();
    if (edited_)
        presetError_.clear();
    isoValues_ = o.isoValues;
    if (o.appearance) {
        appearance_ = *o.appearance;
        if (appearance_.relativeToRange && range_)
            appearance_ = appearance_.resolvedFor(*range_);
        if (!isoValues_.empty()) {
            // The scene's iso list as the appearance's surfaces, styled as buildScene styles it.
            appearance_.isosurfaces = render::isoSurfacesFor(isoValues_, appearance_.color);
            isoValues_.clear();
        }
    }
    noShade_ = o.noShade;
    lightingOverride_ = {o.ambient, o.diffuse, o.specular, o.specularPower};
    sampleDistanceMm_ = o.sampleDistanceMm;
    cropBox_ = o.crop;
    planes_ = o.planes;
    planesPoint_ = o.planesPointMm;
    planesWindow_ = o.planesWindow;
    planesOnly_ = o.planesOnly;
    if (!volume_) {
        optionsPending_ = true;
        syncWidgets();
        return;
    }
    if (!edited_)
        reloadFromPreset(true);
    syncWidgets();
}

void AppearancePanel::applyTo(render::RenderOptions& o) const {
    o.preset = presetBox_->currentData().toString().toStdString();
    o.tfPath.clear();
    if (edited_) {
        o.appearance = appearance_;
        o.shiftHu = 0;  // already in the edited curves
    } else {
        o.appearance.reset();
        o.shiftHu = shiftBox_->value();
    }
    o.mode = render::renderModeFromString(modeBox_->currentData().toString().toStdString());
    o.isoValues = isoValues_;
    o.noShade = noShade_;
    o.ambient = lightingOverride_[0];
    o.diffuse = lightingOverride_[1];
    o.specular = lightingOverride_[2];
    o.specularPower = lightingOverride_[3];
    o.sampleDistanceMm = sampleDistanceMm_;
    o.crop = cropBox_;
    o.planes = planes_ && render::modeDrawsPlanes(mode());
    o.planesPointMm = planesPoint_;
    o.planesWindow = planesWindow_;
    o.planesOnly = planesOnly_;
}

void AppearancePanel::setPlanesPoint(const Vec3d& pointMm, bool notify) {
    planesPoint_ = pointMm;
    if (planes_ && notify)
        changed(true);
}

render::RenderMode AppearancePanel::mode() const {
    render::RenderOptions o;
    o.mode = render::renderModeFromString(modeBox_->currentData().toString().toStdString());
    const auto mode = render::renderModeFor(o, appearance_);
    return mode ? *mode : render::RenderMode::Composite;
}

std::string AppearancePanel::effectiveMode() const {
    return render::toString(mode());
}

double AppearancePanel::defaultSampleDistanceMm() const {
    return volume_ ? render::sampleDistanceMm(*volume_, render::RenderOptions{}) : 0;
}

double AppearancePanel::isoSliderValue(int position) const {
    if (!range_)
        return 0;
    return range_->min + (range_->max - range_->min) * position / double(kIsoSteps);
}

int AppearancePanel::isoSliderPosition(double value) const {
    if (!range_ || !(range_->max > range_->min))
        return 0;
    return int(std::lround(
        std::clamp((value - range_->min) / (range_->max - range_->min), 0.0, 1.0) * kIsoSteps));
}

void AppearancePanel::updateCropRanges() {
    const QSignalBlocker b0(crop_[0]), b1(crop_[1]), b2(crop_[2]), b3(crop_[3]), b4(crop_[4]),
        b5(crop_[5]);
    for (int a = 0; a < 3; ++a) {
        const int n = volume_ ? int(volume_->dims()[a]) : 1;
        crop_[std::size_t(2 * a)]->setRange(0, n - 1);
        crop_[std::size_t(2 * a + 1)]->setRange(0, n - 1);
    }
}

void AppearancePanel::syncIsoWidgets() {
    const bool was = updating_;
    updating_ = true;
    const int current = std::max(0, isoBox_->currentIndex());
    {
        const QSignalBlocker block(isoBox_);
        isoBox_->clear();
        for (std::size_t i = 0; i < appearance_.isosurfaces.size(); ++i) {
            isoBox_->addItem(QString("surface %1 at %2")
                                 .arg(i + 1)
                                 .arg(appearance_.isosurfaces[i].value, 0, 'g', 5));
        }
        isoBox_->setCurrentIndex(std::min(current, isoBox_->count() - 1));
    }
    const int i = isoBox_->currentIndex();
    const bool has = i >= 0 && std::size_t(i) < appearance_.isosurfaces.size();
    if (has) {
        const auto& s = appearance_.isosurfaces[std::size_t(i)];
        isoValue_->setValue(isoSliderPosition(s.value));
        isoOpacity_->setValue(int(std::lround(s.opacity * 100)));
        setSwatch(isoColor_, toQColor(s.rgb));
    }
    for (QWidget* w :
         std::initializer_list<QWidget*>{isoValue_, isoOpacity_, isoColor_, isoRemove_})
        w->setEnabled(has);
    updating_ = was;
    updateLabels();
}

void AppearancePanel::syncWidgets() {
    const bool was = updating_;
    updating_ = true;
    if (range_)
        editor_->setDomain(range_->min, range_->max);
    editor_->setFunctions(appearance_.scalarOpacity, appearance_.color);
    shadingBox_->setChecked(appearance_.shading.enabled && !noShade_);
    for (int k = 0; k < 4; ++k) {
        const double v =
            lightingOverride_[std::size_t(k)].value_or(shadingTerm(appearance_.shading, k));
        lighting_[std::size_t(k)]->setValue(lightingPosition(k, v));
    }
    const double base = defaultSampleDistanceMm();
    int q = kQualityDefault;
    if (sampleDistanceMm_ > 0 && base > 0) {
        q = int(std::lround(kQualityDefault - 2.0 * std::log2(sampleDistanceMm_ / base)));
    }
    quality_->setValue(std::clamp(q, 0, kQualitySteps));
    syncCropSliders();
    planesBox_->setChecked(planes_);
    updating_ = was;
    syncIsoWidgets();
    updateEnabled();
    updatePresetInfo();
}

void AppearancePanel::syncCropSliders() {
    const bool was = updating_;
    updating_ = true;
    for (int a = 0; a < 3; ++a) {
        const int n = volume_ ? int(volume_->dims()[a]) : 1;
        const int lo = cropBox_ ? int(std::clamp<std::int64_t>(cropBox_->lower[a], 0, n - 1)) : 0;
        const int hi =
            cropBox_ ? int(std::clamp<std::int64_t>(cropBox_->upper[a], lo, n - 1)) : n - 1;
        crop_[std::size_t(2 * a)]->setValue(lo);
        crop_[std::size_t(2 * a + 1)]->setValue(hi);
    }
    updating_ = was;
}

void AppearancePanel::updateLabels() {
    for (int k = 0; k < 4; ++k) {
        const double v = lightingValue(k, lighting_[std::size_t(k)]->value());
        lightingLabel_[std::size_t(k)]->setText(k == 3 ? QString::number(v, 'f', 0)
                                                       : QString::number(v, 'f', 2));
    }
    const double step = sampleDistanceMm_ > 0 ? sampleDistanceMm_ : defaultSampleDistanceMm();
    qualityLabel_->setText(volume_ ? QString("%1 mm").arg(step, 0, 'g', 3) : QString("-"));
    for (int a = 0; a < 3; ++a) cropLabel_[std::size_t(a)]->setText(cropLabelText(a));
    const int i = isoBox_->currentIndex();
    if (i >= 0 && std::size_t(i) < appearance_.isosurfaces.size()) {
        const auto& s = appearance_.isosurfaces[std::size_t(i)];
        isoValueLabel_->setText(QString::number(s.value, 'g', 5));
        isoOpacityLabel_->setText(QString::number(s.opacity, 'f', 2));
    } else {
        isoValueLabel_->setText("-");
        isoOpacityLabel_->setText("-");
    }
}

QString AppearancePanel::cropLabelText(int axis) const {
    const int lo = crop_[std::size_t(2 * axis)]->value();
    const int hi = crop_[std::size_t(2 * axis + 1)]->value();
    if (!volume_)
        return QString("%1..%2").arg(lo).arg(hi);
    render::CropBox box = fullCropBox(*volume_);
    box.lower[axis] = lo;
    box.upper[axis] = hi;
    return cropAxisText(*volume_, box, axis);
}

void AppearancePanel::updateEnabled() {
    const render::RenderMode current = mode();
    isoGroup_->setVisible(current == render::RenderMode::Isosurface);
    planesBox_->setEnabled(render::modeDrawsPlanes(current));
    editor_->setEnabled(range_.has_value());
    resetCurves_->setEnabled(range_.has_value());
    const bool shading = shadingBox_->isChecked();
    for (auto* s : lighting_) s->setEnabled(shading);
    for (auto* s : crop_) s->setEnabled(volume_ != nullptr);
    quality_->setEnabled(volume_ != nullptr);
    updateLabels();
}

}  // namespace lucent::viewer
