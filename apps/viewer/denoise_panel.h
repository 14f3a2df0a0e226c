// DenoisePanel: the side column's "Speckle reduction" group: the method (off, median,
// bilateral, diffusion; lucent::denoise), its strength, the filter's progress and a note that
// the views show the filtered values. It holds no filtering logic: the window runs the filter
// (viewer_denoise.cpp) when onChanged fires.
#pragma once

#include <lucent/scene/scene_file.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QLabel>
#include <QProgressBar>
#include <functional>
#include <optional>

namespace lucent::viewer {

class DenoisePanel : public QGroupBox {
public:
    explicit DenoisePanel(QWidget* parent = nullptr);

    // The choice shown (nullopt: off). The strength is kept exactly as given (a scene's 1.234
    // is saved back as 1.234), the box showing it to two decimals.
    std::optional<scene::Denoising> value() const;
    // Shows a choice without calling onChanged.
    void setValue(const std::optional<scene::Denoising>& denoising);
    // The filter running (the progress bar shown, at fraction 0..1) or not; status: one line
    // under the controls ("filtering ...", "filtered in 1.2 s", an error).
    void setRunning(bool running);
    void setProgress(double fraction);
    void setStatus(const QString& text);

    std::function<void()> onChanged;  // the user changed the method or the strength

    QComboBox* methodBox() const { return method_; }
    QDoubleSpinBox* strengthSpin() const { return strength_; }
    QProgressBar* progressBar() const { return progress_; }
    QLabel* statusLabel() const { return status_; }

private:
    QComboBox* method_ = nullptr;
    QDoubleSpinBox* strength_ = nullptr;
    QProgressBar* progress_ = nullptr;
    QLabel* status_ = nullptr;
    double exactStrength_ = 1;  // the value as given, the spin box's rounded one aside
};

}  // namespace lucent::viewer
