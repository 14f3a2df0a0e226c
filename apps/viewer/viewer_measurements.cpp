// ViewerWindow's measurements: the Measure group, the list, scenes and export.
#include <lucent/io/output_guard.h>

#include <QFileDialog>
#include <QStatusBar>
#include <algorithm>

#include "roi_stats_worker.h"
#include "viewer_window.h"

namespace lucent::viewer {

QWidget* ViewerWindow::buildMeasurePanel(QWidget* parent) {
    measureTable_ = new MeasurementTable(parent);
    measureTable_->onTool = [this](MeasureTool tool) { setMeasureTool(tool); };
    measureTable_->onSelected = [this](int row) { selectMeasurement(row); };
    measureTable_->onDelete = [this](int row) { removeMeasurement(row); };
    measureTable_->onClear = [this] { clearMeasurements(); };
    measureTable_->onExport = [this] { exportMeasurementsDialog(); };
    for (auto* v : {axial_, coronal_, sagittal_})
        v->onMeasurement = [this](scene::Measurement m) { addMeasurement(std::move(m)); };
    return measureTable_;
}

void ViewerWindow::setMeasureTool(MeasureTool tool) {
    measureTool_ = tool;
    for (auto* v : {axial_, coronal_, sagittal_}) v->setMeasureTool(tool);
    measureTable_->setTool(tool);
}

void ViewerWindow::addMeasurement(scene::Measurement m) {
    if (!volume_ || measurements_.size() >= scene::kMaxMeasurements)
        return;
    measurements_.push_back(measureOrPost(std::move(m)));
    selectedMeasurement_ = int(measurements_.size()) - 1;
    showMeasurements();
    if (measurements_.back().pending)
        return;  // the status line comes with the values
    statusBar()->showMessage(QString("%1: %2")
                                 .arg(QString::fromStdString(measurements_.back().measurement.kind))
                                 .arg(QString::fromStdString(valueText(measurements_.back()))),
                             8000);
}

MeasuredItem ViewerWindow::measureOrPost(scene::Measurement m) {
    const std::uint64_t id = ++nextMeasurementId_;
    const bool roi = m.kind == "rectangle" || m.kind == "ellipse";
    if (!roi || RoiStatsWorker::roiVoxels(*volume_, m) < RoiStatsWorker::kAsyncVoxels) {
        // A ruler, an angle or a small ROI: well under a millisecond, shown at once.
        MeasuredItem item = measure(*volume_, std::move(m));
        item.id = id;
        return item;
    }
    // A large ROI visits up to a 1024^2 layer (16-19 ms): on the worker, the row says so.
    if (!roiWorker_) {
        roiWorker_ =
            std::make_unique<RoiStatsWorker>([this](std::uint64_t done, MeasuredItem item) {
                auto shared = std::make_shared<MeasuredItem>(std::move(item));
                QMetaObject::invokeMethod(
                    this, [this, done, shared] { roiMeasured(done, std::move(*shared)); },
                    Qt::QueuedConnection);
            });
    }
    roiWorker_->post(id, volume_, m);
    MeasuredItem item{std::move(m), std::nullopt, "measuring ..."};
    item.id = id;
    item.pending = true;
    return item;
}

void ViewerWindow::roiMeasured(std::uint64_t id, MeasuredItem item) {
    // Deleted since, or a previous volume's (a new volume clears the list): dropped.
    const auto it = std::find_if(measurements_.begin(), measurements_.end(),
                                 [id](const MeasuredItem& m) { return m.id == id; });
    if (it == measurements_.end())
        return;
    item.id = id;
    item.pending = false;
    *it = std::move(item);
    showMeasurements();
    statusBar()->showMessage(QString("%1: %2")
                                 .arg(QString::fromStdString(it->measurement.kind))
                                 .arg(QString::fromStdString(valueText(*it))),
                             8000);
}

bool ViewerWindow::measurementsPending() const {
    return std::any_of(measurements_.begin(), measurements_.end(),
                       [](const MeasuredItem& m) { return m.pending; });
}

bool ViewerWindow::removeMeasurement(int index) {
    if (index < 0 || index >= int(measurements_.size()))
        return false;
    measurements_.erase(measurements_.begin() + index);
    selectedMeasurement_ = -1;
    showMeasurements();
    return true;
}

void ViewerWindow::clearMeasurements() {
    measurements_.clear();
    selectedMeasurement_ = -1;
    showMeasurements();
}

void ViewerWindow::setMeasurements(const std::vector<scene::Measurement>& list) {
    if (!volume_ || loading_) {
        pendingMeasurements_ = list;  // measured on the volume being opened
        return;
    }
    measurements_.clear();
    if (volume_) {
        for (const auto& m : list) measurements_.push_back(measureOrPost(m));
    }
    selectedMeasurement_ = -1;
    showMeasurements();
}

void ViewerWindow::selectMeasurement(int index) {
    selectedMeasurement_ = index >= 0 && index < int(measurements_.size()) ? index : -1;
    if (selectedMeasurement_ >= 0) {
        // The slices go to the measurement (an ROI's or ruler's middle).
        const auto& points = measurements_[std::size_t(index)].measurement.pointsMm;
        const Vec3d at = points.size() == 3 ? points[1] : (points[0] + points[1]) * 0.5;
        setCrosshair(at);
    }
    showMeasurements();
}

void ViewerWindow::showMeasurements() {
    for (auto* v : {axial_, coronal_, sagittal_})
        v->setMeasurements(measurements_, selectedMeasurement_);
    measureTable_->setItems(measurements_);
    if (selectedMeasurement_ >= 0) {
        const QSignalBlocker block(measureTable_->table());
        measureTable_->table()->selectRow(selectedMeasurement_);
    }
}

Result<void> ViewerWindow::exportMeasurements(const std::filesystem::path& path) const {
    LUCENT_TRY(io::checkOutputExtension(path, {".csv", ".json"}, "CSV or JSON"));
    LUCENT_TRY(io::checkOutputs({inputPath_}, {{path}}));
    // An ROI still "measuring ..." on the worker is measured here (16-19 ms each at most): the
    // file always holds every value; the worker's result still updates the table later.
    std::vector<MeasuredItem> items = measurements_;
    for (MeasuredItem& item : items) {
        if (item.pending && volume_) {
            const std::uint64_t id = item.id;
            item = measure(*volume_, item.measurement);
            item.id = id;
        }
    }
    return viewer::exportMeasurements(path, items);
}

void ViewerWindow::exportMeasurementsDialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, "Export measurements", "measurements.csv", "CSV (*.csv);;JSON (*.json)");
    if (path.isEmpty())
        return;
    if (auto done = exportMeasurements(path.toStdString()); !done)
        showError(done.error().describe());
    else
        statusBar()->showMessage(
            QString("wrote %1 measurements to %2").arg(measurements_.size()).arg(path), 5000);
}

}  // namespace lucent::viewer
