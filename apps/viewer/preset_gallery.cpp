// The preset gallery's list and its render worker.
#include "preset_gallery.h"

#include <lucent/render/render_options.h>
#include <lucent/render/renderer.h>
#include <lucent/transfer/presets.h>

#include <QElapsedTimer>
#include <QVBoxLayout>
#include <cctype>

namespace lucent::viewer {

namespace {
constexpr int kNameRole = Qt::UserRole;
}

PresetGallery::PresetGallery(QWidget* parent) : QWidget(parent, Qt::Window) {
    setObjectName("presetGallery");
    setWindowTitle("Lucent - preset gallery");
    auto* layout = new QVBoxLayout(this);
    list_ = new QListWidget(this);
    list_->setObjectName("presetGalleryList");
    list_->setViewMode(QListView::IconMode);
    list_->setIconSize(QSize(kSide, kSide));
    list_->setGridSize(QSize(kSide + 24, kSide + 36));
    list_->setResizeMode(QListView::Adjust);
    list_->setMovement(QListView::Static);
    list_->setUniformItemSizes(true);
    layout->addWidget(list_, 1);
    status_ = new QLabel(this);
    status_->setObjectName("presetGalleryStatus");
    layout->addWidget(status_);
    resize(4 * (kSide + 24) + 40, 2 * (kSide + 36) + 70);
    QObject::connect(list_, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
        if (item && onPresetChosen)
            onPresetChosen(item->data(kNameRole).toString().toStdString());
    });
}

PresetGallery::~PresetGallery() {
    cancel();
    if (worker_.joinable())
        worker_.join();
}

std::vector<std::string> PresetGallery::presetsFor(const std::string& modality) {
    std::string prefix;
    for (const char c : modality) prefix += char(std::tolower(static_cast<unsigned char>(c)));
    prefix += '-';
    std::vector<std::string> fitting;
    for (const auto& name : transfer::presetNames()) {
        if (name.rfind(prefix, 0) == 0 || name == "generic")
            fitting.push_back(name);
    }
    // Only generic fits: a modality without presets of its own gets them all.
    return fitting.size() > 1 ? fitting : transfer::presetNames();
}

void PresetGallery::cancel() {
    generation_.fetch_add(1);
}

void PresetGallery::setVolume(std::shared_ptr<const Volume> volume,
                              const std::string& modality,
                              std::optional<render::Camera> camera,
                              const std::string& current) {
    const std::uint64_t gen = generation_.fetch_add(1) + 1;
    if (worker_.joinable())
        worker_.join();  // returns soon: its render is cancelled by the new generation
    shownGeneration_ = gen;
    request_ = {volume, modality, camera, current};
    stopped_ = false;
    list_->clear();
    thumbnails_.clear();
    pending_ = 0;
    if (!volume) {
        status_->setText("no volume");
        return;
    }
    const auto presets = presetsFor(modality);
    QPixmap blank(kSide, kSide);
    blank.fill(Qt::black);
    for (const auto& name : presets) {
        auto* item = new QListWidgetItem(QIcon(blank), QString::fromStdString(name), list_);
        item->setData(kNameRole, QString::fromStdString(name));
        item->setToolTip("click to apply " + QString::fromStdString(name));
        if (name == current)
            list_->setCurrentItem(item);
    }
    pending_ = int(presets.size());
    status_->setText(QString("rendering %1 presets ...").arg(pending_));
    worker_ =
        std::thread([this, volume, presets, camera, gen] { render(volume, presets, camera, gen); });
}

void PresetGallery::render(std::shared_ptr<const Volume> volume,
                           std::vector<std::string> presets,
                           std::optional<render::Camera> camera,
                           std::uint64_t gen) {
    render::Renderer renderer;  // one brick grid for all the presets
    for (const auto& name : presets) {
        if (generation_.load() != gen)
            return;
        QElapsedTimer timer;
        timer.start();
        render::RenderOptions options;
        options.preset = name;
        options.width = kSide;
        options.height = kSide;
        options.camera = camera;
        QImage image;
        std::string error;
        auto setup = render::buildScene(volume, options);
        if (!setup) {
            error = setup.error().describe();
        } else {
            auto result = renderer.render(setup->scene, setup->params, [this, gen](double) {
                return generation_.load() == gen;
            });
            if (!result)
                error = result.error().describe();
            else if (result->cancelled)
                return;
            else
                image = QImage(result->image.rgba.data(), result->image.width, result->image.height,
                               result->image.width * 4, QImage::Format_RGBA8888)
                            .copy();
        }
        const double ms = double(timer.nsecsElapsed()) / 1e6;
        QMetaObject::invokeMethod(
            this, [this, gen, name, image, error, ms] { deliver(gen, name, image, error, ms); },
            Qt::QueuedConnection);
    }
}

void PresetGallery::deliver(std::uint64_t gen,
                            const std::string& preset,
                            QImage image,
                            const std::string& error,
                            double ms) {
    if (gen != shownGeneration_)
        return;
    --pending_;
    lastRenderMs_ = ms;
    for (int i = 0; i < list_->count(); ++i) {
        QListWidgetItem* item = list_->item(i);
        if (item->data(kNameRole).toString().toStdString() != preset)
            continue;
        if (!image.isNull()) {
            thumbnails_[preset] = image;
            item->setIcon(QIcon(QPixmap::fromImage(image)));
        } else {
            item->setToolTip(QString::fromStdString(error));
        }
    }
    if (stopped_)
        return;  // the status says the rest waits for the window to show again
    status_->setText(pending_ > 0 ? QString("rendering ... %1 to go").arg(pending_)
                                  : QString("%1 presets; click one to apply").arg(list_->count()));
}

void PresetGallery::hideEvent(QHideEvent* event) {
    // Nobody sees the thumbnails: the worker stops (those already rendered still arrive).
    if (pending_ > 0 && !stopped_) {
        cancel();
        stopped_ = true;
        status_->setText("stopped while hidden");
    }
    QWidget::hideEvent(event);
}

void PresetGallery::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (stopped_ && pending_ > 0 && request_.volume) {
        const Request again = request_;  // setVolume replaces request_
        setVolume(again.volume, again.modality, again.camera, again.current);
    }
}

QImage PresetGallery::thumbnail(const std::string& preset) const {
    const auto it = thumbnails_.find(preset);
    return it == thumbnails_.end() ? QImage() : it->second;
}

}  // namespace lucent::viewer
