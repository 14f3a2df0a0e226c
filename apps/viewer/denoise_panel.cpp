#include "denoise_panel.h"

#include <lucent/volume/denoise.h>

#include <QFormLayout>
#include <QSignalBlocker>
#include <algorithm>

namespace lucent::viewer {

DenoisePanel::DenoisePanel(QWidget* parent) : QGroupBox("Speckle reduction", parent) {
    setObjectName("denoisePanel");
    auto* form = new QFormLayout(this);
    method_ = new QComboBox(this);
    method_->setObjectName("denoiseMethod");
    method_->addItem("off", QString());
    for (const auto m : {DenoiseMethod::Median, DenoiseMethod::Bilateral, DenoiseMethod::Diffusion})
        method_->addItem(toString(m), QString(toString(m)));
    method_->setToolTip(
        "3D median, bilateral or Perona-Malik diffusion of the volume (as `lucent render "
        "--denoise`), for ultrasound speckle and noisy CT/MR");
    form->addRow("Method", method_);
    strength_ = new QDoubleSpinBox(this);
    strength_->setObjectName("denoiseStrength");
    strength_->setRange(0.1, 10);  // DenoiseOptions::strength's range
    strength_->setDecimals(2);
    strength_->setSingleStep(0.25);
    strength_->setValue(1);
    strength_->setKeyboardTracking(false);  // applied on Enter: each value filters the volume
    strength_->setEnabled(false);
    strength_->setToolTip("median: radius in voxels; bilateral: the sigmas; diffusion: steps");
    form->addRow("Strength", strength_);
    progress_ = new QProgressBar(this);
    progress_->setObjectName("denoiseProgress");
    progress_->setRange(0, 100);
    progress_->hide();
    form->addRow(progress_);
    status_ = new QLabel(this);
    status_->setObjectName("denoiseStatus");
    status_->setWordWrap(true);
    status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    form->addRow(status_);
    // What a reader of the slices must know: the values there are the filtered ones.
    auto* note = new QLabel(
        "When on, the 3D view, the slices and the value under the cursor show the filtered "
        "volume; off shows the acquired values.",
        this);
    note->setObjectName("denoiseNote");
    note->setWordWrap(true);
    note->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    form->addRow(note);
    QObject::connect(method_, &QComboBox::currentIndexChanged, this, [this] {
        strength_->setEnabled(method_->currentIndex() > 0);
        if (onChanged)
            onChanged();
    });
    QObject::connect(strength_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        exactStrength_ = v;
        if (method_->currentIndex() > 0 && onChanged)
            onChanged();
    });
}

std::optional<scene::Denoising> DenoisePanel::value() const {
    const QString method = method_->currentData().toString();
    if (method.isEmpty())
        return std::nullopt;
    return scene::Denoising{method.toStdString(), exactStrength_};
}

void DenoisePanel::setValue(const std::optional<scene::Denoising>& denoising) {
    const QSignalBlocker blockMethod(method_), blockStrength(strength_);
    const int i = denoising ? method_->findData(QString::fromStdString(denoising->method)) : 0;
    method_->setCurrentIndex(std::max(i, 0));
    exactStrength_ = denoising ? denoising->strength : 1;
    strength_->setValue(exactStrength_);
    strength_->setEnabled(method_->currentIndex() > 0);
}

void DenoisePanel::setRunning(bool running) {
    progress_->setValue(0);
    progress_->setVisible(running);
}

void DenoisePanel::setProgress(double fraction) {
    progress_->setValue(int(fraction * 100));
}

void DenoisePanel::setStatus(const QString& text) {
    status_->setText(text);
}

}  // namespace lucent::viewer
