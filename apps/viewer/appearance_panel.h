// AppearancePanel: the viewer's side panel for how the volume looks. Preset, mode and shift;
// the transfer-function editor over the histogram; the isosurfaces (value, colour, opacity);
// shading and its four coefficients; quality (the sample distance); a crop box; the three
// planes in 3D. It holds no rendering logic: applyTo() writes the choices into
// render::RenderOptions and the window hands those to the 3D view (lucent::render::buildScene
// does the rest), so a saved scene carries them.
//
// The curves the editor shows are the preset resolved for the volume's value range with the
// shift applied. Until they are edited the options name the preset (and the shift); once they
// are edited (curves, isosurfaces) the options carry the whole appearance inline. Changing the
// preset or the shift reloads the curves from the preset.
#pragma once

#include <lucent/render/render_options.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/modality_guess.h>
#include <lucent/volume/volume.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <QWidget>
#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tf_editor.h"
#include "tf_editor_frame.h"

namespace lucent::viewer {

class AppearancePanel : public QWidget {
public:
    explicit AppearancePanel(QWidget* parent = nullptr);
    ~AppearancePanel() override;

    // The volume being viewed: its value range (the editor's axis), its histogram (computed on
    // a worker thread) and its dimensions (the crop sliders). Reloads the curves from the preset
    // and clears the crop, unless options set by setOptions() are waiting for this volume.
    void setVolume(std::shared_ptr<const Volume> volume);
    // Shows options read from a scene file (preset, mode, inline appearance, shading,
    // quality, crop, planes) without calling onChanged.
    void setOptions(const render::RenderOptions& options);
    // Writes the panel's choices into options; the input, camera and size are left alone.
    void applyTo(render::RenderOptions& options) const;
    // The point the three planes in 3D pass through (the linked crosshair); calls onChanged
    // when the planes are shown and notify is true.
    void setPlanesPoint(const Vec3d& pointMm, bool notify = true);

    // The appearance the panel edits: resolved for the value range, shift applied.
    const transfer::Appearance& appearance() const { return appearance_; }
    // True when the options carry the appearance inline (the curves or surfaces were edited).
    bool appearanceEdited() const { return edited_; }
    // The render mode the options give ("preset default" resolved through the appearance).
    render::RenderMode mode() const;
    std::string effectiveMode() const;  // its name
    // The volume's modality as "automatic" sees it (tag or guess).
    const ModalityGuess& modalityGuess() const { return guess_; }

    // Called after every change; full is false while a slider or an editor point is dragged.
    std::function<void(bool full)> onChanged;
    // Picks an isosurface colour (default QColorDialog); tests replace it.
    std::function<std::optional<QColor>(const QColor& initial)> pickColor;

    QComboBox* presetBox() const { return presetBox_; }
    QComboBox* modeBox() const { return modeBox_; }
    QDoubleSpinBox* shiftBox() const { return shiftBox_; }
    // The preset's description under the preset box (and, for "automatic", the modality).
    QLabel* presetInfo() const { return presetInfo_; }
    TfEditor* tfEditor() const { return editor_; }
    TfEditorFrame* tfEditorFrame() const { return editorFrame_; }
    QCheckBox* shadingBox() const { return shadingBox_; }
    // 0 ambient, 1 diffuse, 2 specular, 3 specular power.
    QSlider* lightingSlider(int which) const { return lighting_[std::size_t(which)]; }
    // Quality 0..8: 4 = the renderer's default sample distance (half the smallest spacing);
    // each step right divides the distance by sqrt(2) (finer, slower), each step left
    // multiplies it by sqrt(2).
    QSlider* qualitySlider() const { return quality_; }
    // Crop: voxel index sliders, axis 0..2, lower or upper end.
    QSlider* cropSlider(int axis, bool upper) const {
        return crop_[std::size_t(2 * axis + (upper ? 1 : 0))];
    }
    // The crop of one axis as the patient positions of the kept extent's two faces along the
    // patient axis the index axis runs closest to, right / anterior / inferior first:
    // "R 12.0 mm … L 80.5 mm" (crop_box.h).
    QLabel* cropLabel(int axis) const { return cropLabel_[std::size_t(axis)]; }
    // The crop box (nullopt: the whole volume) and setting it from the views' handles (full:
    // false while a handle is dragged); calls onChanged. Reset: the whole volume.
    const std::optional<render::CropBox>& crop() const { return cropBox_; }
    void setCrop(const std::optional<render::CropBox>& box, bool full);
    QPushButton* cropResetButton() const { return cropReset_; }
    // Shows the box with its handles in the 3D and slice views (the window draws it).
    QCheckBox* cropBoxShown() const { return cropShown_; }
    QCheckBox* planesBox() const { return planesBox_; }
    QComboBox* isoSurfaceBox() const { return isoBox_; }
    QSlider* isoValueSlider() const { return isoValue_; }
    QSlider* isoOpacitySlider() const { return isoOpacity_; }
    QPushButton* isoColorButton() const { return isoColor_; }

private:
    // The constructor's pieces: each group box of the column, then its behaviour.
    void buildLookControls(QVBoxLayout* outer);  // preset, mode, shift
    void buildTfControls(QVBoxLayout* outer);
    void buildIsoControls(QVBoxLayout* outer);
    void buildShadingControls(QVBoxLayout* outer);
    void buildQualityControls(QVBoxLayout* outer);  // quality, crop, planes
    void connectLookControls();
    void connectIsoControls();
    void connectShadingAndQuality();
    void connectCropAndPlanes();
    // keepSceneChoices: keep the shading overrides and iso list setOptions() gave.
    void reloadFromPreset(bool keepSceneChoices = false);
    void editorChanged(bool final);
    void syncWidgets();  // every control from the state (no onChanged)
    void syncIsoWidgets();
    void syncCropSliders();
    void updateLabels();
    QString cropLabelText(int axis) const;
    void updatePresetInfo();
    void updateCropRanges();
    void updateEnabled();
    void changed(bool full);
    void editIso(const std::function<void(transfer::IsoSurfaceStyle&)>& edit);
    double isoSliderValue(int position) const;
    int isoSliderPosition(double value) const;
    double defaultSampleDistanceMm() const;
    void startHistogram();

    std::shared_ptr<const Volume> volume_;
    std::optional<ValueRange> range_;
    ModalityGuess guess_;  // what "automatic" picks the preset for
    transfer::Appearance appearance_;
    bool edited_ = false;
    std::string presetError_;        // the preset failed to load: shown instead of its description
    bool optionsPending_ = false;    // setOptions() before setVolume(): keep them for the volume
    bool updating_ = false;          // widgets being set from the state: no onChanged
    std::vector<double> isoValues_;  // a scene's "iso" list without an inline appearance
    bool noShade_ = false;
    std::array<std::optional<double>, 4> lightingOverride_;
    double sampleDistanceMm_ = 0;  // 0: the renderer's default
    std::optional<render::CropBox> cropBox_;
    bool planes_ = false;
    std::optional<Vec3d> planesPoint_;
    std::optional<transfer::ValueInterval> planesWindow_;
    bool planesOnly_ = false;

    QComboBox* presetBox_ = nullptr;
    QComboBox* modeBox_ = nullptr;
    QDoubleSpinBox* shiftBox_ = nullptr;
    QLabel* presetInfo_ = nullptr;
    TfEditor* editor_ = nullptr;
    TfEditorFrame* editorFrame_ = nullptr;
    QPushButton* resetCurves_ = nullptr;
    QWidget* isoGroup_ = nullptr;
    QComboBox* isoBox_ = nullptr;
    QSlider* isoValue_ = nullptr;
    QLabel* isoValueLabel_ = nullptr;
    QPushButton* isoColor_ = nullptr;
    QSlider* isoOpacity_ = nullptr;
    QLabel* isoOpacityLabel_ = nullptr;
    QPushButton* isoAdd_ = nullptr;
    QPushButton* isoRemove_ = nullptr;
    QCheckBox* shadingBox_ = nullptr;
    std::array<QSlider*, 4> lighting_{};
    std::array<QLabel*, 4> lightingLabel_{};
    QSlider* quality_ = nullptr;
    QLabel* qualityLabel_ = nullptr;
    std::array<QSlider*, 6> crop_{};
    std::array<QLabel*, 3> cropLabel_{};
    QPushButton* cropReset_ = nullptr;
    QCheckBox* cropShown_ = nullptr;
    QCheckBox* planesBox_ = nullptr;

    std::atomic<std::uint64_t> histogramGeneration_{0};
    std::thread histogramThread_;
};

}  // namespace lucent::viewer
