// ViewerWindow's mesh export (File > Export isosurface mesh): the isosurface of the voxels in
// the crop box (the cut closed, as the cropped render looks solid there), decimated on request
// with lucent::surface::decimate (meshoptimizer), written atomically by extension.
#include <lucent/io/output_guard.h>
#include <lucent/surface/isosurface.h>
#include <lucent/surface/mesh_processing.h>
#include <lucent/surface/mesh_writers.h>

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QStatusBar>
#include <cmath>

#include "crop_box.h"
#include "viewer_window.h"

namespace lucent::viewer {

namespace {
Result<std::size_t> exportMeshOf(const Volume& volume,
                                 const std::filesystem::path& path,
                                 const ViewerWindow::MeshExport& o,
                                 const ProgressFn& progress) {
    if (!surface::meshFormatFromPath(path)) {
        return makeError(ErrorCode::InvalidArgument, "unknown mesh format (use .stl, .ply or .obj)",
                         path);
    }
    if (!std::isfinite(o.iso))
        return makeError(ErrorCode::InvalidArgument, "the iso value must be finite", path);
    if (!(o.keepFraction > 0 && o.keepFraction <= 1)) {
        return makeError(ErrorCode::InvalidArgument,
                         "the fraction of triangles kept must be in (0, 1], got " +
                             std::to_string(o.keepFraction),
                         path);
    }
    surface::IsosurfaceOptions options;
    options.iso = o.iso;
    options.progress = progress;
    Result<surface::Mesh> mesh = makeError(ErrorCode::Internal, "no mesh");
    if (o.crop) {
        // Below the iso value outside the cut, so that the surface closes there.
        const double fill = std::min(volume.range().min, o.iso - 1);
        LUCENT_ASSIGN_OR_RETURN(const Volume cropped,
                                cropVolume(volume, *o.crop, o.closeCut, fill));
        mesh = surface::extractIsosurface(cropped, options);
    } else {
        mesh = surface::extractIsosurface(volume, options);
    }
    if (!mesh) {
        Error e = mesh.error();
        if (e.path.empty())
            e.path = path;
        return e;
    }
    if (o.keepFraction < 1)
        LUCENT_TRY(surface::decimate(*mesh, o.keepFraction));
    LUCENT_TRY(surface::writeMesh(*mesh, path));
    return mesh->triangleCount();
}
}  // namespace

ViewerWindow::MeshExport ViewerWindow::meshExportDefaults() const {
    MeshExport m;
    m.iso = defaultIsoValue();
    m.crop = panel_->crop();
    return m;
}

Result<std::size_t> ViewerWindow::exportMesh(const std::filesystem::path& path,
                                             double iso,
                                             const ProgressFn& progress) const {
    MeshExport m = meshExportDefaults();
    m.iso = iso;
    return exportMesh(path, m, progress);
}

Result<std::size_t> ViewerWindow::exportMesh(const std::filesystem::path& path,
                                             const MeshExport& options,
                                             const ProgressFn& progress) const {
    if (!volume_)
        return makeError(ErrorCode::InvalidArgument, "no volume is loaded", path);
    LUCENT_TRY(io::checkOutputs({inputPath_}, {{path}}));  // never over the input
    return exportMeshOf(*shownVolume(), path, options, progress);
}

void ViewerWindow::exportMeshAsync(const std::filesystem::path& path, double iso) {
    if (!volume_) {
        showError(makeError(ErrorCode::InvalidArgument, "no volume is loaded", path).describe());
        return;
    }
    MeshExport m = meshExportDefaults();
    m.iso = iso;
    exportMeshAsync(path, m);
}

void ViewerWindow::exportMeshAsync(const std::filesystem::path& path, const MeshExport& options) {
    if (!volume_) {
        showError(makeError(ErrorCode::InvalidArgument, "no volume is loaded", path).describe());
        return;
    }
    if (auto ok = io::checkOutputs({inputPath_}, {{path}}); !ok) {
        showError(ok.error().describe());
        return;
    }
    const std::uint64_t gen = exportGeneration_.fetch_add(1) + 1;
    if (exporter_.joinable())
        exporter_.join();  // the previous export is cancelled
    exporting_ = true;
    progress_->setValue(0);
    progress_->show();
    const double iso = options.iso;
    statusBar()->showMessage(QString("extracting the isosurface at %1 ...").arg(iso));
    exporter_ = std::thread([this, gen, volume = shownVolume(), path, options] {
        const ProgressFn progress = [this, gen](double fraction) {
            QMetaObject::invokeMethod(
                this,
                [this, gen, fraction] {
                    if (gen == exportGeneration_.load())
                        progress_->setValue(int(fraction * 100));
                },
                Qt::QueuedConnection);
            return gen == exportGeneration_.load();
        };
        auto result =
            std::make_shared<Result<std::size_t>>(exportMeshOf(*volume, path, options, progress));
        QMetaObject::invokeMethod(
            this,
            [this, gen, path, options, result] {
                if (gen != exportGeneration_.load())
                    return;
                exporting_ = false;
                progress_->hide();
                if (!*result) {
                    showError(result->error().describe());
                    return;
                }
                lastError_.clear();
                statusBar()->showMessage(
                    QString("exported %1 triangles (iso %2%3%4) to %5")
                        .arg(qulonglong(**result))
                        .arg(options.iso)
                        .arg(options.crop ? ", inside the crop box" : "")
                        .arg(options.keepFraction < 1
                                 ? QString(", decimated to %1 %").arg(options.keepFraction * 100)
                                 : QString())
                        .arg(QString::fromStdString(path.string())));
            },
            Qt::QueuedConnection);
    });
}

void ViewerWindow::exportMeshDialog() {
    if (!volume_) {
        showError("no volume is loaded: File > Open first");
        return;
    }
    const QString path = QFileDialog::getSaveFileName(this, "Export isosurface mesh", "surface.stl",
                                                      "Meshes (*.stl *.ply *.obj)");
    if (path.isEmpty())
        return;
    // The iso value, the crop and the decimation in one dialog.
    QDialog dialog(this);
    dialog.setWindowTitle("Export isosurface mesh");
    auto* form = new QFormLayout(&dialog);
    const ValueRange range = volume_->range();
    const MeshExport defaults = meshExportDefaults();
    auto* iso = new QDoubleSpinBox(&dialog);
    iso->setRange(range.min, range.max);
    iso->setDecimals(range.max - range.min >= 100 ? 0 : 3);
    iso->setValue(defaults.iso);
    iso->setToolTip("voxels >= the value are inside");
    auto* crop = new QCheckBox("Only the voxels in the crop box", &dialog);
    crop->setChecked(defaults.crop.has_value());
    crop->setEnabled(defaults.crop.has_value());
    auto* close = new QCheckBox("Close the surface at the cut", &dialog);
    close->setChecked(true);
    close->setEnabled(defaults.crop.has_value());
    QObject::connect(crop, &QCheckBox::toggled, close, &QWidget::setEnabled);
    auto* keep = new QDoubleSpinBox(&dialog);
    keep->setRange(1, 100);
    keep->setDecimals(0);
    keep->setSuffix(" % of the triangles");
    keep->setValue(100);
    keep->setToolTip("decimation (meshoptimizer): fewer triangles, the shape kept");
    form->addRow("Iso value", iso);
    form->addRow(crop);
    form->addRow(close);
    form->addRow("Keep", keep);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted)
        return;
    MeshExport m;
    m.iso = iso->value();
    m.crop = crop->isChecked() ? defaults.crop : std::nullopt;
    m.closeCut = close->isChecked();
    m.keepFraction = keep->value() / 100;
    exportMeshAsync(path.toStdString(), m);
}

}  // namespace lucent::viewer
