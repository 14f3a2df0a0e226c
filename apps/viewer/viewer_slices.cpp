// ViewerWindow's Slices group: the thick slab (mode and thickness, all three views) and cine
// (one view played through at a rate).
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QPushButton>

#include "viewer_window.h"

namespace lucent::viewer {

QWidget* ViewerWindow::buildSlicePanel(QWidget* parent) {
    auto* group = new QGroupBox("Slices", parent);
    auto* form = new QFormLayout(group);
    slabModeBox_ = new QComboBox(group);
    slabModeBox_->addItem("thin slice", -1);
    slabModeBox_->addItem("MIP slab", int(mpr::SlabMode::Mip));
    slabModeBox_->addItem("MinIP slab", int(mpr::SlabMode::MinIp));
    slabModeBox_->addItem("mean slab", int(mpr::SlabMode::Mean));
    slabModeBox_->setToolTip("a thick slab through each slice: maximum, minimum or mean");
    slabThickness_ = new QDoubleSpinBox(group);
    slabThickness_->setRange(0.1, 1000);
    slabThickness_->setValue(10);
    slabThickness_->setSuffix(" mm");
    slabThickness_->setKeyboardTracking(false);
    slabThickness_->setToolTip("the slab's total thickness, centred on the slice");
    cineView_ = new QComboBox(group);
    cineView_->addItems({"Axial", "Coronal", "Sagittal"});
    cineFps_ = new QDoubleSpinBox(group);
    cineFps_->setRange(1, SliceView::kMaxCineFps);
    cineFps_->setValue(10);
    cineFps_->setSuffix(" fps");
    cineFps_->setDecimals(0);
    auto* play = new QPushButton("Play", group);
    play->setCheckable(true);
    play->setToolTip(
        "cine: play through the slices of the chosen view, looping (Space in a "
        "slice view plays that view)");
    cinePlay_ = play;
    form->addRow("Slab", slabModeBox_);
    form->addRow("Thickness", slabThickness_);
    form->addRow("Cine", cineView_);
    form->addRow(cineFps_, play);
    QObject::connect(slabModeBox_, &QComboBox::currentIndexChanged, this,
                     [this] { applySlabControls(); });
    QObject::connect(slabThickness_, &QDoubleSpinBox::valueChanged, this,
                     [this] { applySlabControls(); });
    const auto applyCine = [this] {
        SliceView* views[] = {axial_, coronal_, sagittal_};
        for (int i = 0; i < 3; ++i) {
            views[i]->setCine(cinePlay_->isChecked() && i == cineView_->currentIndex(),
                              cineFps_->value());
        }
        cinePlay_->setText(cinePlay_->isChecked() ? "Stop" : "Play");
    };
    QObject::connect(play, &QPushButton::toggled, this, applyCine);
    QObject::connect(cineView_, &QComboBox::currentIndexChanged, this, applyCine);
    QObject::connect(cineFps_, &QDoubleSpinBox::valueChanged, this, applyCine);
    return group;
}

void ViewerWindow::applySlabControls() {
    const int mode = slabModeBox_->currentData().toInt();
    slabThickness_->setEnabled(mode >= 0);
    for (auto* v : {axial_, coronal_, sagittal_})
        v->setSlab(mode >= 0 ? slabThickness_->value() : 0, mpr::SlabMode(std::max(0, mode)));
}

void ViewerWindow::setSlab(double thicknessMm, mpr::SlabMode mode) {
    const QSignalBlocker bm(slabModeBox_), bt(slabThickness_);
    if (thicknessMm > 0) {
        slabModeBox_->setCurrentIndex(slabModeBox_->findData(int(mode)));
        slabThickness_->setValue(thicknessMm);
    } else {
        slabModeBox_->setCurrentIndex(0);
    }
    applySlabControls();
}

}  // namespace lucent::viewer
