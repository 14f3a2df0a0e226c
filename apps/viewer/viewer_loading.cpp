// ViewerWindow's loading: the loader thread (series listing, then reading, both cancelled by a
// newer load), the series chooser, the reader-warning bar and the geometry dialog of image
// stacks. The reading itself is lucent::io::open's; this file only carries UI state.
#include <lucent/io/open.h>

#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QStatusBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <mutex>

#include "viewer_window.h"

namespace lucent::viewer {

namespace {

// The options as recorded (scene files, Edit geometry): without the loader's callbacks.
io::ReadOptions withoutCallbacks(io::ReadOptions options) {
    options.progress = {};
    options.warn = {};
    return options;
}

// Image stacks and raw files have no geometry of their own: the user may have to give it.
bool geometryEditable(const Volume* volume) {
    return volume &&
           (volume->info().sourceFormat == "image-stack" || volume->info().sourceFormat == "raw");
}

}  // namespace

ViewerWindow::SeriesChooser ViewerWindow::dialogSeriesChooser(QWidget* parent) {
    return
        [parent](const std::vector<io::DicomSeriesSummary>& series) -> std::optional<std::string> {
            QDialog dialog(parent);
            dialog.setWindowTitle("Lucent");
            auto* layout = new QVBoxLayout(&dialog);
            layout->addWidget(new QLabel("This folder holds several series:", &dialog));
            auto* list = new QListWidget(&dialog);
            list->setObjectName("seriesList");
            for (const auto& s : series) {
                auto* item = new QListWidgetItem(
                    QString("%1 - %2, %3 images, %4 x %5")
                        .arg(s.description.empty() ? QString("(no description)")
                                                   : QString::fromStdString(s.description))
                        .arg(QString::fromStdString(s.modality))
                        .arg(s.imageCount)
                        .arg(s.columns)
                        .arg(s.rows),
                    list);
                // The UID is the item's identity: labels can repeat (two runs of the same
                // protocol).
                item->setData(Qt::UserRole, QString::fromStdString(s.seriesInstanceUid));
                item->setToolTip(QString::fromStdString(s.seriesInstanceUid));
            }
            list->setCurrentRow(0);
            layout->addWidget(list);
            auto* buttons =
                new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
            QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
            QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
            QObject::connect(list, &QListWidget::itemDoubleClicked, &dialog, &QDialog::accept);
            layout->addWidget(buttons);
            dialog.resize(480, 300);
            if (dialog.exec() != QDialog::Accepted || !list->currentItem())
                return std::nullopt;
            return list->currentItem()->data(Qt::UserRole).toString().toStdString();
        };
}

io::ReadOptions ViewerWindow::loaderOptions(io::ReadOptions options,
                                            std::uint64_t gen,
                                            std::shared_ptr<std::vector<std::string>> warnings) {
    // Progress goes to the status bar's bar; a newer load (or closing the window) cancels.
    options.progress = [this, gen](double fraction) {
        QMetaObject::invokeMethod(
            this,
            [this, gen, fraction] {
                if (gen == loadGeneration_.load())
                    progress_->setValue(int(fraction * 100));
            },
            Qt::QueuedConnection);
        return gen == loadGeneration_.load();
    };
    options.warn = [warnings](const std::string& message) {
        static std::mutex m;  // readers may warn from their worker threads
        const std::lock_guard lock(m);
        if (warnings)
            warnings->push_back(message);
    };
    return options;
}

void ViewerWindow::openPathAsync(const std::filesystem::path& path, io::ReadOptions options) {
    const std::uint64_t gen = loadGeneration_.fetch_add(1) + 1;
    if (loader_.joinable())
        loader_.join();  // the previous load or listing returns soon: it is cancelled
    loading_ = true;
    progress_->setValue(0);
    progress_->show();
    std::error_code ec;
    if (!chooseSeries_ || options.seriesUid || !std::filesystem::is_directory(path, ec)) {
        startLoad(path, std::move(options), gen);
        return;
    }
    // A folder: list its DICOM series on the loader thread (every header is read), then ask.
    statusBar()->showMessage(
        QString("listing the series in %1 ...").arg(QString::fromStdString(path.string())));
    loader_ = std::thread([this, gen, path, options] {
        using SeriesList = Result<std::vector<io::DicomSeriesSummary>>;
        auto series = std::make_shared<SeriesList>(std::vector<io::DicomSeriesSummary>{});
        const auto format = io::detectFormat(path);
        if (format && *format == io::Format::Dicom) {
            io::ReadOptions listOptions = loaderOptions({}, gen, nullptr);
            listOptions.threads = options.threads;
            *series = io::listDicomSeries(path, listOptions);
        }
        QMetaObject::invokeMethod(
            this,
            [this, gen, path, options, series]() mutable {
                if (gen != loadGeneration_.load())
                    return;  // superseded while listing
                if (*series && (*series)->size() > 1) {
                    progress_->hide();
                    const auto uid = chooseSeries_(**series);
                    if (gen != loadGeneration_.load())
                        return;  // another load began while asking
                    if (!uid) {
                        loading_ = false;
                        statusBar()->showMessage("loading cancelled", 5000);
                        return;
                    }
                    options.seriesUid = *uid;
                    progress_->show();
                }
                startLoad(path, std::move(options), gen);  // a listing error: the reader reports it
            },
            Qt::QueuedConnection);
    });
}

void ViewerWindow::startLoad(const std::filesystem::path& path,
                             io::ReadOptions options,
                             std::uint64_t gen) {
    if (loader_.joinable())
        loader_.join();  // the listing thread, done once it has posted
    statusBar()->showMessage(QString("loading %1 ...").arg(QString::fromStdString(path.string())));
    loader_ = std::thread([this, gen, path, options = withoutCallbacks(std::move(options))] {
        auto warnings = std::make_shared<std::vector<std::string>>();
        auto volume =
            std::make_shared<Result<Volume>>(io::open(path, loaderOptions(options, gen, warnings)));
        QMetaObject::invokeMethod(
            this,
            [this, gen, path, options, volume, warnings] {
                if (gen != loadGeneration_.load())
                    return;
                loading_ = false;
                progress_->hide();
                pendingReadOptions_ = options;
                pendingWarnings_ = *warnings;
                loaded(path, std::move(*volume));
            },
            Qt::QueuedConnection);
    });
}

void ViewerWindow::buildWarningBar() {
    auto* bar = new QFrame(this);
    bar->setObjectName("warningBar");
    bar->setFrameShape(QFrame::StyledPanel);
    bar->setStyleSheet("#warningBar { background: #fff3cd; } QLabel { color: #664d03; }");
    auto* row = new QHBoxLayout(bar);
    row->setContentsMargins(6, 3, 6, 3);
    warningLabel_ = new QLabel(bar);
    warningLabel_->setWordWrap(true);
    warningLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    row->addWidget(warningLabel_, 1);
    auto* edit = new QPushButton("Edit geometry...", bar);
    edit->setToolTip(
        "set the voxel spacing and the slice orientation of this image stack, then reload it");
    QObject::connect(edit, &QPushButton::clicked, this, [this] { editGeometryDialog(); });
    editGeometryButton_ = edit;
    row->addWidget(edit);
    auto* close = new QToolButton(bar);
    close->setText("x");
    close->setToolTip("hide this message");
    close->setAutoRaise(true);
    QObject::connect(close, &QToolButton::clicked, bar, &QWidget::hide);
    row->addWidget(close);
    bar->hide();
    warningBar_ = bar;
}

QString ViewerWindow::warningText() const {
    return warningLabel_->text();
}

void ViewerWindow::showWarnings(const std::vector<std::string>& warnings) {
    QStringList lines;
    for (const auto& w : warnings) lines << QString::fromStdString(w);
    warningLabel_->setText(lines.join('\n'));
    editGeometryButton_->setVisible(geometryEditable(volume_.get()));
    warningBar_->setVisible(!warnings.empty());
}

void ViewerWindow::editGeometryDialog() {
    if (!geometryEditable(volume_.get())) {
        showError("only image stacks and raw files take a geometry from the user");
        return;
    }
    QDialog dialog(this);
    dialog.setObjectName("geometryDialog");
    dialog.setWindowTitle("Edit geometry");
    auto* form = new QFormLayout(&dialog);
    const Vec3d current = readOptions_.spacingMm.value_or(volume_->spacingMm());
    QDoubleSpinBox* spacing[3];
    const char* names[3] = {"spacingX", "spacingY", "spacingZ"};
    const char* labels[3] = {"Spacing X (columns, mm)", "Spacing Y (rows, mm)",
                             "Spacing Z (files, mm)"};
    for (int c = 0; c < 3; ++c) {
        spacing[c] = new QDoubleSpinBox(&dialog);
        spacing[c]->setObjectName(names[c]);
        spacing[c]->setDecimals(4);
        spacing[c]->setRange(0.0001, 1000);
        spacing[c]->setValue(current[c]);
        form->addRow(labels[c], spacing[c]);
    }
    const bool stack = volume_->info().sourceFormat == "image-stack";
    auto* orientation = new QComboBox(&dialog);
    orientation->setObjectName("stackOrientation");
    orientation->setEditable(true);  // any three letters the reader takes
    for (const auto& [letters, name] :
         {std::pair{"LPS", "axial"}, {"PIL", "sagittal"}, {"LIP", "coronal"}}) {
        orientation->addItem(QString("%1 (%2)").arg(letters, name), QString(letters));
    }
    const int known = orientation->findData(QString::fromStdString(readOptions_.stackOrientation));
    if (known >= 0)
        orientation->setCurrentIndex(known);
    else
        orientation->setEditText(QString::fromStdString(readOptions_.stackOrientation));
    orientation->setToolTip("where the column, row and file axes point (patient directions)");
    orientation->setEnabled(stack);
    form->addRow("Slice orientation", orientation);
    auto* flip = new QCheckBox("files run superior to inferior (reverse their order)", &dialog);
    flip->setObjectName("flipSlices");
    flip->setChecked(readOptions_.flipSlices);
    flip->setEnabled(stack);
    form->addRow(flip);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    form->addRow(buttons);
    if (dialog.exec() != QDialog::Accepted)
        return;
    // An item's data, or the letters typed (the text before any " (name)").
    QString letters = orientation->currentData().toString();
    if (orientation->currentText() != orientation->itemText(orientation->currentIndex())) {
        letters = orientation->currentText().section(' ', 0, 0).trimmed().toUpper();
    }
    reloadWithGeometry({spacing[0]->value(), spacing[1]->value(), spacing[2]->value()},
                       letters.toStdString(), flip->isChecked());
}

void ViewerWindow::reloadWithGeometry(const Vec3d& spacingMm,
                                      const std::string& stackOrientation,
                                      bool flipSlices) {
    if (readPath_.empty())
        return;
    io::ReadOptions options = readOptions_;
    options.spacingMm = spacingMm;
    options.stackOrientation = stackOrientation;
    options.flipSlices = flipSlices;
    openPathAsync(readPath_, options);
}

}  // namespace lucent::viewer
