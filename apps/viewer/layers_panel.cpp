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
    QObject::connect(colormap_, &QComboBox::currentIndexChanged, this, [this] { changed(); });
    for (auto* spin : {low_, high_})
        QObject::connect(spin, &QDoubleSpinBox::valueChanged, this, [this] { changed(); });
    showLayers({}, {}, {});
}

void LayersPanel::changed() {
    if (!updating_ && onChanged)
        onChanged();
}

void LayersPanel::showLayers(const SliceLayers& layers,
                             const QString& segmentationName,
                             const QString& overlayName) {
    updating_ = true;
    const bool seg = layers.labels != nullptr;
    segmentationName_->setText(seg ? segmentationName
                                   : "no segmentation (File > Open segmentation...)");
    segmentOpacity_->setValue(int(std::lround(layers.segmentOptions.opacity * 100)));
    outline_->setChecked(layers.segmentOptions.outline);
    labels_->clear();
    if (seg) {
        for (const int label : layers.labels->labels()) {
            const auto style = layers.colors.styleOf(label);
            auto* item = new QListWidgetItem(
                swatch(style.color),
                QString("%1  %2").arg(label).arg(QString::fromStdString(style.name)), labels_);
            item->setData(Qt::UserRole, label);
            item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
            item->setCheckState(style.visible ? Qt::Checked : Qt::Unchecked);
        }
    }
    for (QWidget* w : std::initializer_list<QWidget*>{segmentOpacity_, outline_, labels_})
        w->setEnabled(seg);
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
    layers.segmentOptions.opacity = float(segmentOpacity_->value()) / 100.f;
    layers.segmentOptions.outline = outline_->isChecked();
    for (int row = 0; row < labels_->count(); ++row) {
        const QListWidgetItem* item = labels_->item(row);
        const int label = item->data(Qt::UserRole).toInt();
        auto style = layers.colors.styleOf(label);
        style.visible = item->checkState() == Qt::Checked;
        layers.colors.set(label, style);
    }
    layers.overlayStyle.colormap = overlay::Colormap(colormap_->currentData().toInt());
    layers.overlayStyle.low = low_->value();
    layers.overlayStyle.high = high_->value();
    layers.overlayStyle.opacity = float(overlayOpacity_->value()) / 100.f;
}

}  // namespace lucent::viewer
