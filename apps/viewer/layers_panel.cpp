#include "layers_panel.h"

#include <QFormLayout>
#include <QPixmap>
#include <QSignalBlocker>
#include <algorithm>
#include <cmath>

namespace lucent::viewer {

namespace {

QSlider* percentSlider(QWidget* parent, const char* name) {
    auto* s = new QSlider(Qt::Horizontal, parent);
    s->setObjectName(name);
    s->setRange(0, 100);
    return s;
}

QIcon swatch(const Vec3f& color) {
    QPixmap p(12, 12);
    p.fill(QColor::fromRgbF(std::clamp(color.x, 0.f, 1.f), std::clamp(color.y, 0.f, 1.f),
                            std::clamp(color.z, 0.f, 1.f)));
    return QIcon(p);
}

}  // namespace

LayersPanel::LayersPanel(QWidget* parent) : QGroupBox("Layers", parent) {
    setObjectName("layersPanel");
    auto* form = new QFormLayout(this);
    segmentationName_ = new QLabel("no segmentation (File > Open segmentation...)", this);
    segmentationName_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    form->addRow(segmentationName_);
    // The picker: the segmentations in drawing order (later over earlier), the last added picked.
    segmentationBox_ = new QComboBox(this);
    segmentationBox_->setObjectName("segmentationBox");
    segmentationBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    segmentationBox_->setMinimumContentsLength(8);
    removeSegmentation_ = new QPushButton("Remove segmentation", this);
    removeSegmentation_->setObjectName("removeSegmentation");
    removeSegmentation_->setToolTip("Remove the picked segmentation from the views");
    form->addRow("Segmentation", segmentationBox_);
    form->addRow(removeSegmentation_);  // a row of its own: the side column is narrow
    segmentOpacity_ = percentSlider(this, "segmentOpacity");
    form->addRow("Fill", segmentOpacity_);
    outline_ = new QCheckBox("Outline", this);
    outline_->setObjectName("segmentOutline");
    form->addRow(outline_);
    labels_ = new QListWidget(this);
    labels_->setObjectName("labelList");
    labels_->setMaximumHeight(140);
    form->addRow(labels_);
    overlayName_ = new QLabel("no overlay (File > Open overlay...)", this);
    overlayName_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    form->addRow(overlayName_);
    colormap_ = new QComboBox(this);
    colormap_->setObjectName("overlayColormap");
    for (const auto m : overlay::allColormaps()) colormap_->addItem(overlay::toString(m), int(m));
    form->addRow("Colour map", colormap_);
    low_ = new QDoubleSpinBox(this);
    low_->setObjectName("overlayLow");
    high_ = new QDoubleSpinBox(this);
    high_->setObjectName("overlayHigh");
    for (auto* spin : {low_, high_}) {
        spin->setRange(-1e9, 1e9);
        spin->setDecimals(3);
        spin->setKeyboardTracking(false);
    }
    form->addRow("Low", low_);
    form->addRow("High", high_);
    overlayOpacity_ = percentSlider(this, "overlayOpacity");
    form->addRow("Opacity", overlayOpacity_);

    for (QSlider* s : {segmentOpacity_, overlayOpacity_})
        QObject::connect(s, &QSlider::valueChanged, this, [this] { changed(); });
    QObject::connect(outline_, &QCheckBox::toggled, this, [this] { changed(); });
    QObject::connect(labels_, &QListWidget::itemChanged, this, [this] { changed(); });
    QObject::connect(segmentationBox_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (!updating_)
            showSegmentation(index);
    });
    QObject::connect(removeSegmentation_, &QPushButton::clicked, this, [this] {
        if (onRemoveSegmentation && pickedSegmentation() >= 0)
            onRemoveSegmentation(pickedSegmentation());
    });
    QObject::connect(colormap_, &QComboBox::currentIndexChanged, this, [this] { changed(); });
    for (auto* spin : {low_, high_})
        QObject::connect(spin, &QDoubleSpinBox::valueChanged, this, [this] { changed(); });
    showLayers({}, {});
}

void LayersPanel::changed() {
    if (updating_)
        return;
    applyTo(shown_);  // picking another segmentation and back shows these edits
    if (onChanged)
        onChanged();
}

void LayersPanel::showSegmentation(int index) {
    const bool wasUpdating = updating_;
    updating_ = true;
    const bool seg = index >= 0 && std::size_t(index) < shown_.segmentations.size();
    const SliceSegmentation* s = seg ? &shown_.segmentations[std::size_t(index)] : nullptr;
    const segment::SliceOverlayOptions options = s ? s->options : segment::SliceOverlayOptions{};
    segmentOpacity_->setValue(int(std::lround(options.opacity * 100)));
    outline_->setChecked(options.outline);
    labels_->clear();
    if (s) {
        for (const int label : s->labels->labels()) {
            const auto style = s->colors.styleOf(label);
            auto* item = new QListWidgetItem(
                swatch(style.color),
                QString("%1  %2").arg(label).arg(QString::fromStdString(style.name)), labels_);
            item->setData(Qt::UserRole, label);
            item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
            item->setCheckState(style.visible ? Qt::Checked : Qt::Unchecked);
        }
    }
    for (QWidget* w : std::initializer_list<QWidget*>{segmentOpacity_, outline_, labels_,
                                                      segmentationBox_, removeSegmentation_})
        w->setEnabled(seg);
    updating_ = wasUpdating;
}

void LayersPanel::showLayers(const SliceLayers& layers, const QString& overlayName, int picked) {
    updating_ = true;
    const int count = int(layers.segmentations.size());
    if (picked < 0)
        picked = segmentationBox_->currentIndex();
    picked = count == 0 ? -1 : std::clamp(picked, 0, count - 1);
    shown_ = layers;
    segmentationName_->setText(count == 0 ? "no segmentation (File > Open segmentation...)"
                               : count == 1
                                   ? "1 segmentation"
                                   : QString("%1 segmentations, drawn in order").arg(count));
    segmentationBox_->clear();
    for (int i = 0; i < count; ++i) {
        const auto& name = layers.segmentations[std::size_t(i)].name;
        segmentationBox_->addItem(QString("%1  %2").arg(i + 1).arg(QString::fromStdString(name)));
    }
    segmentationBox_->setCurrentIndex(picked);
    showSegmentation(picked);
    const bool ov = layers.overlay != nullptr;
    overlayName_->setText(ov ? overlayName : "no overlay (File > Open overlay...)");
    colormap_->setCurrentIndex(colormap_->findData(int(layers.overlayStyle.colormap)));
    if (ov) {
        // Steps of about 1/100 of the overlay's range.
        const ValueRange r = layers.overlay->range();
        const double step = std::max(1e-6, (r.max - r.min) / 100);
        for (auto* spin : {low_, high_}) {
            spin->setSingleStep(step);
            spin->setDecimals(step >= 1 ? 1 : step >= 0.01 ? 3 : 6);
        }
    }
    low_->setValue(layers.overlayStyle.low);
    high_->setValue(layers.overlayStyle.high);
    overlayOpacity_->setValue(int(std::lround(layers.overlayStyle.opacity * 100)));
    for (QWidget* w : std::initializer_list<QWidget*>{colormap_, low_, high_, overlayOpacity_})
        w->setEnabled(ov);
    updating_ = false;
}

void LayersPanel::applyTo(SliceLayers& layers) const {
    const int picked = pickedSegmentation();
    if (picked >= 0 && std::size_t(picked) < layers.segmentations.size()) {
        SliceSegmentation& s = layers.segmentations[std::size_t(picked)];
        s.options.opacity = float(segmentOpacity_->value()) / 100.f;
        s.options.outline = outline_->isChecked();
        for (int row = 0; row < labels_->count(); ++row) {
            const QListWidgetItem* item = labels_->item(row);
            const int label = item->data(Qt::UserRole).toInt();
            auto style = s.colors.styleOf(label);
            style.visible = item->checkState() == Qt::Checked;
            s.colors.set(label, style);
        }
    }
    layers.overlayStyle.colormap = overlay::Colormap(colormap_->currentData().toInt());
    layers.overlayStyle.low = low_->value();
    layers.overlayStyle.high = high_->value();
    layers.overlayStyle.opacity = float(overlayOpacity_->value()) / 100.f;
}

}  // namespace lucent::viewer
