// PresetGallery: View > Preset gallery. A grid of small 3D renders of the current volume, one
// per appearance preset that fits its modality (ct-* for CT, mr-* for MR, us-* for US, and
// generic; every preset for an unknown modality), from the 3D view's camera. The renders run
// on a worker thread (lucent::render, kSide x kSide each) and appear one by one; a new volume
// or Refresh cancels those in progress, and so does hiding the window (showing it again
// renders those not done). A click applies the preset (the owner sets the
// appearance panel's preset box).
#pragma once

#include <lucent/render/camera.h>
#include <lucent/volume/volume.h>

#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QWidget>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lucent::viewer {

class PresetGallery : public QWidget {
public:
    explicit PresetGallery(QWidget* parent = nullptr);
    ~PresetGallery() override;

    static constexpr int kSide = 128;
    // The presets offered for a modality ("CT", "MR", "US"; anything else: all), in the
    // library's listing order.
    static std::vector<std::string> presetsFor(const std::string& modality);

    // Lists the presets for this volume and renders their thumbnails on the worker; `current`
    // is the preset shown now (its item is selected).
    void setVolume(std::shared_ptr<const Volume> volume,
                   const std::string& modality,
                   std::optional<render::Camera> camera,
                   const std::string& current);
    void cancel();
    bool rendering() const { return pending_ > 0 && !stopped_; }
    // Thumbnails received (for tests: none arrive once the window is hidden).
    int thumbnailCount() const { return int(thumbnails_.size()); }
    QListWidget* list() const { return list_; }
    QLabel* statusLabel() const { return status_; }
    // The thumbnail rendered for a preset (null until it arrives).
    QImage thumbnail(const std::string& preset) const;
    // The wall-clock time of the last thumbnail (scene set-up and render, ms).
    double lastRenderMs() const { return lastRenderMs_; }

    std::function<void(const std::string& preset)> onPresetChosen;

protected:
    void hideEvent(QHideEvent* event) override;
    void showEvent(QShowEvent* event) override;

private:
    void render(std::shared_ptr<const Volume> volume,
                std::vector<std::string> presets,
                std::optional<render::Camera> camera,
                std::uint64_t generation);
    void deliver(std::uint64_t generation,
                 const std::string& preset,
                 QImage image,
                 const std::string& error,
                 double ms);

    QListWidget* list_ = nullptr;
    QLabel* status_ = nullptr;
    std::map<std::string, QImage> thumbnails_;
    int pending_ = 0;
    double lastRenderMs_ = 0;
    std::uint64_t shownGeneration_ = 0;
    // The request shown, to render again when the window is shown after a hide stopped it.
    struct Request {
        std::shared_ptr<const Volume> volume;
        std::string modality;
        std::optional<render::Camera> camera;
        std::string current;
    };
    Request request_;
    bool stopped_ = false;  // hidden while rendering: the worker was cancelled
    std::atomic<std::uint64_t> generation_{0};
    std::thread worker_;
};

}  // namespace lucent::viewer
