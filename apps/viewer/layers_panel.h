// LayersPanel: the side column's "Layers" group, the look of the segmentations and the overlay
// the slice views draw (slice_layers.h): a list of the segmentations (as Slicer's segmentation
// picker) with a Remove button, and for the picked one its opacity, outline and labels (name,
// colour swatch, visibility); the overlay's colour map, range and opacity. It holds no drawing
// logic: applyTo() writes the choices into SliceLayers and the window hands those to the views.
#pragma once

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSlider>
#include <functional>

#include "slice_layers.h"

namespace lucent::viewer {

class LayersPanel : public QGroupBox {
public:
    explicit LayersPanel(QWidget* parent = nullptr);

    // Shows these layers (sources and styles) without calling onChanged, with the segmentation
    // `picked` (clamped; -1: the one picked before) in the controls; the label list is rebuilt
    // from its label map's labels and colour table.
    void showLayers(const SliceLayers& layers, const QString& overlayName, int picked = -1);
    // Writes the panel's choices (the picked segmentation's opacity, outline and visibility;
    // the overlay style) into layers.
    void applyTo(SliceLayers& layers) const;
    // The segmentation the controls edit (-1: none); picking another shows its look.
    int pickedSegmentation() const { return segmentationBox_->currentIndex(); }
    void pickSegmentation(int index) { segmentationBox_->setCurrentIndex(index); }

    std::function<void()> onChanged;
    std::function<void(int index)> onRemoveSegmentation;  // the Remove button: the picked one

    QComboBox* segmentationBox() const { return segmentationBox_; }
    QPushButton* removeSegmentationButton() const { return removeSegmentation_; }
    QSlider* segmentOpacity() const { return segmentOpacity_; }
    QCheckBox* outlineBox() const { return outline_; }
    QListWidget* labelList() const { return labels_; }
    QComboBox* colormapBox() const { return colormap_; }
    QDoubleSpinBox* lowSpin() const { return low_; }
    QDoubleSpinBox* highSpin() const { return high_; }
    QSlider* overlayOpacity() const { return overlayOpacity_; }

private:
    void changed();
    void showSegmentation(int index);  // the picked one's look in the controls

    QLabel* segmentationName_ = nullptr;
    QComboBox* segmentationBox_ = nullptr;
    QPushButton* removeSegmentation_ = nullptr;
    QSlider* segmentOpacity_ = nullptr;
    QCheckBox* outline_ = nullptr;
    QListWidget* labels_ = nullptr;
    QLabel* overlayName_ = nullptr;
    QComboBox* colormap_ = nullptr;
    QDoubleSpinBox* low_ = nullptr;
    QDoubleSpinBox* high_ = nullptr;
    QSlider* overlayOpacity_ = nullptr;
    bool updating_ = false;  // showLayers() in progress: no onChanged
    SliceLayers shown_;      // what showLayers() showed, with the user's edits since
};

}  // namespace lucent::viewer
