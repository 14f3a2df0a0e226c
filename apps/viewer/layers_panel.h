// LayersPanel: the side column's "Layers" group, the look of the segmentation and the overlay
// the slice views draw (slice_layers.h): segment opacity and outline, the labels (name, colour
// swatch, visibility), the overlay's colour map, range and opacity. It holds no drawing logic:
// applyTo() writes the choices into SliceLayers and the window hands those to the views.
#pragma once

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QListWidget>
#include <QSlider>
#include <functional>

#include "slice_layers.h"

namespace lucent::viewer {

class LayersPanel : public QGroupBox {
public:
    explicit LayersPanel(QWidget* parent = nullptr);

    // Shows these layers (sources and styles) without calling onChanged; the label list is
    // rebuilt from the label map's labels and the colour table.
    void showLayers(const SliceLayers& layers,
                    const QString& segmentationName,
                    const QString& overlayName);
    // Writes the panel's choices (opacity, outline, visibility, overlay style) into layers.
    void applyTo(SliceLayers& layers) const;

    std::function<void()> onChanged;

    QSlider* segmentOpacity() const { return segmentOpacity_; }
    QCheckBox* outlineBox() const { return outline_; }
    QListWidget* labelList() const { return labels_; }
    QComboBox* colormapBox() const { return colormap_; }
    QDoubleSpinBox* lowSpin() const { return low_; }
    QDoubleSpinBox* highSpin() const { return high_; }
    QSlider* overlayOpacity() const { return overlayOpacity_; }

private:
    void changed();

    QLabel* segmentationName_ = nullptr;
    QSlider* segmentOpacity_ = nullptr;
    QCheckBox* outline_ = nullptr;
    QListWidget* labels_ = nullptr;
    QLabel* overlayName_ = nullptr;
    QComboBox* colormap_ = nullptr;
    QDoubleSpinBox* low_ = nullptr;
    QDoubleSpinBox* high_ = nullptr;
    QSlider* overlayOpacity_ = nullptr;
    bool updating_ = false;  // showLayers() in progress: no onChanged
};

}  // namespace lucent::viewer
