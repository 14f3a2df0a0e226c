// ViewerWindow's measurements: the Measure group, the list, scenes and export.
#include <lucent/io/output_guard.h>

#include <QFileDialog>
#include <QStatusBar>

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
    // Bounded: an ROI visits one voxel layer (at most ~1M voxels, a few ms), once.
    measurements_.push_back(measure(*volume_, std::move(m)));
    selectedMeasurement_ = int(measurements_.size()) - 1;
    showMeasurements();
    statusBar()->showMessage(QString("%1: %2")
                                 .arg(QString::fromStdString(measurements_.back().measurement.kind))
                                 .arg(QString::fromStdString(valueText(measurements_.back()))),
                             8000);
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
        for (const auto& m : list) measurements_.push_back(measure(*volume_, m));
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
    return viewer::exportMeasurements(path, measurements_);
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
