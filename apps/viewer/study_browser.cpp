// The study browser's tree, fed by the scan worker through queued calls on the UI thread.
#include "study_browser.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QPainter>
#include <QVBoxLayout>

namespace lucent::viewer {

namespace {

QString field(const io::DicomSeriesSummary& s, const char* keyword) {
    for (const auto& [k, v] : s.patientFields) {
        if (k == keyword)
            return QString::fromStdString(v).trimmed();
    }
    return {};
}

// A DICOM date (YYYYMMDD) as YYYY-MM-DD; anything else as given.
QString dicomDate(const QString& d) {
    if (d.size() == 8 && d.toLongLong() > 0)
        return d.left(4) + '-' + d.mid(4, 2) + '-' + d.mid(6, 2);
    return d;
}

// A person name's components (family^given^middle^prefix^suffix) joined with spaces.
QString personName(const QString& pn) {
    QStringList parts = pn.split('^', Qt::SkipEmptyParts);
    for (auto& p : parts) p = p.trimmed();
    return parts.join(' ');
}

}  // namespace

StudyBrowser::StudyBrowser(QWidget* parent) : QWidget(parent, Qt::Window) {
    setObjectName("studyBrowser");
    setWindowTitle("Lucent - DICOM browser");
    auto* layout = new QVBoxLayout(this);
    folder_ = new QLabel(this);
    folder_->setObjectName("browserFolder");
    folder_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(folder_);
    tree_ = new QTreeWidget(this);
    tree_->setObjectName("studyTree");
    tree_->setColumnCount(4);
    tree_->setHeaderLabels({"Patient / study / series", "Modality", "Images", "Size"});
    tree_->setIconSize(QSize(StudyScanWorker::kThumbnailSide, StudyScanWorker::kThumbnailSide));
    tree_->header()->setSectionResizeMode(NameColumn, QHeaderView::Stretch);
    for (const int c : {ModalityColumn, ImagesColumn, SizeColumn})
        tree_->header()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
    tree_->header()->setStretchLastSection(false);
    tree_->setUniformRowHeights(false);
    layout->addWidget(tree_, 1);
    auto* row = new QHBoxLayout;
    status_ = new QLabel(this);
    status_->setObjectName("browserStatus");
    row->addWidget(status_, 1);
    cancel_ = new QPushButton("Cancel scan", this);
    cancel_->setObjectName("browserCancel");
    cancel_->setEnabled(false);
    row->addWidget(cancel_);
    load_ = new QPushButton("Load series", this);
    load_->setObjectName("browserLoad");
    row->addWidget(load_);
    layout->addLayout(row);
    resize(640, 520);

    QObject::connect(cancel_, &QPushButton::clicked, this, [this] { cancel(); });
    QObject::connect(load_, &QPushButton::clicked, this,
                     [this] { openSeries(tree_->currentItem()); });
    QObject::connect(tree_, &QTreeWidget::itemDoubleClicked, this,
                     [this](QTreeWidgetItem* item, int) { openSeries(item); });
    QObject::connect(tree_, &QTreeWidget::itemActivated, this,
                     [this](QTreeWidgetItem* item, int) { openSeries(item); });

    worker_ = std::make_unique<StudyScanWorker>(
        [this](std::uint64_t gen, ScannedSeries s) {
            QMetaObject::invokeMethod(
                this,
                [this, gen, s = std::move(s)]() mutable {
                    if (gen == generation_)
                        add(std::move(s));
                },
                Qt::QueuedConnection);
        },
        [this](std::uint64_t gen, bool cancelled, int directories) {
            QMetaObject::invokeMethod(
                this,
                [this, gen, cancelled, directories] {
                    if (gen == generation_)
                        finished(cancelled, directories);
                },
                Qt::QueuedConnection);
        });
}

StudyBrowser::~StudyBrowser() = default;

void StudyBrowser::browse(const std::filesystem::path& root) {
    root_ = root;
    tree_->clear();
    patients_.clear();
    studies_.clear();
    series_.clear();
    folder_->setText(QString::fromStdString(root.string()));
    std::error_code ec;
    if (!std::filesystem::is_directory(root, ec)) {
        worker_->cancel();  // a scan in progress stops; nothing to scan here
        ++generation_;
        scanning_ = false;
        cancel_->setEnabled(false);
        status_->setText(QString("not a folder: %1").arg(QString::fromStdString(root.string())));
        return;
    }
    status_->setText("scanning ...");
    scanning_ = true;
    cancel_->setEnabled(true);
    generation_ = worker_->scan(root);
}

void StudyBrowser::cancel() {
    if (!scanning_)
        return;
    worker_->cancel();
    // The worker's last calls carry the old generation: the tree keeps what it has.
    ++generation_;
    finished(true, -1);
}

QTreeWidgetItem* StudyBrowser::seriesItem(const std::string& uid) const {
    const auto it = series_.find(uid);
    return it == series_.end() ? nullptr : it->second.item;
}

QTreeWidgetItem* StudyBrowser::patientItem(const io::DicomSeriesSummary& s) {
    const QString name = personName(field(s, "PatientName"));
    const QString id = field(s, "PatientID");
    const QString key = id + '\x1f' + name;
    auto& item = patients_[key.toStdString()];
    if (!item) {
        QString label = name.isEmpty() ? QString("(no name)") : name;
        if (!id.isEmpty())
            label += QString("  (ID %1)").arg(id);
        const QString born = dicomDate(field(s, "PatientBirthDate"));
        if (!born.isEmpty())
            label += QString("  born %1").arg(born);
        item = new QTreeWidgetItem(tree_, {label});
        item->setExpanded(true);
    }
    return item;
}

QTreeWidgetItem* StudyBrowser::studyItem(QTreeWidgetItem* patient,
                                         const io::DicomSeriesSummary& s) {
    // The same study UID under another patient is another study (a broken export).
    const std::string key =
        s.studyInstanceUid + '\x1f' + std::to_string(reinterpret_cast<std::uintptr_t>(patient));
    auto& item = studies_[key];
    if (!item) {
        QString label = s.studyDescription.empty() ? QString("(study)")
                                                   : QString::fromStdString(s.studyDescription);
        const QString date = dicomDate(field(s, "StudyDate"));
        if (!date.isEmpty())
            label += "  " + date;
        item = new QTreeWidgetItem(patient, {label});
        item->setToolTip(NameColumn, QString::fromStdString(s.studyInstanceUid));
        item->setExpanded(true);
    }
    return item;
}

void StudyBrowser::add(ScannedSeries found) {
    const io::DicomSeriesSummary& s = found.summary;
    SeriesEntry& entry = series_[s.seriesInstanceUid];
    entry.directories.insert(found.directory);
    entry.images += s.imageCount;
    if (!entry.item) {
        QTreeWidgetItem* study = studyItem(patientItem(s), s);
        entry.item = new QTreeWidgetItem(study);
        entry.item->setText(NameColumn, s.description.empty()
                                            ? QString("(no description)")
                                            : QString::fromStdString(s.description));
        entry.item->setText(ModalityColumn, QString::fromStdString(s.modality));
        entry.item->setText(SizeColumn, QString("%1 x %2").arg(s.columns).arg(s.rows));
        entry.item->setData(NameColumn, kUidRole, QString::fromStdString(s.seriesInstanceUid));
        entry.item->setToolTip(NameColumn, QString::fromStdString(s.seriesInstanceUid));
        if (!found.thumbnail.isNull()) {
            // A grey frame: an all-white or all-black image still reads as an image.
            QPixmap framed = QPixmap::fromImage(found.thumbnail);
            QPainter p(&framed);
            p.setPen(QColor(128, 128, 128));
            p.drawRect(framed.rect().adjusted(0, 0, -1, -1));
            p.end();
            entry.item->setIcon(NameColumn, QIcon(framed));
        }
        entry.item->setTextAlignment(ImagesColumn, Qt::AlignRight | Qt::AlignVCenter);
    }
    // A series spread over several folders: its images add up.
    entry.item->setText(ImagesColumn, QString::number(entry.images));
    if (!tree_->currentItem())
        tree_->setCurrentItem(entry.item);
    status_->setText(QString("scanning ... %1 series").arg(series_.size()));
}

void StudyBrowser::finished(bool cancelled, int directories) {
    scanning_ = false;
    cancel_->setEnabled(false);
    if (cancelled) {
        status_->setText(QString("scan cancelled: %1 series listed").arg(series_.size()));
    } else {
        status_->setText(QString("%1 series in %2 folders%3")
                             .arg(series_.size())
                             .arg(directories)
                             .arg(series_.empty() ? " (no DICOM images found)" : ""));
    }
}

void StudyBrowser::openSeries(QTreeWidgetItem* item) {
    if (!item || !onOpenSeries)
        return;
    const std::string uid = item->data(NameColumn, kUidRole).toString().toStdString();
    const auto it = series_.find(uid);
    if (uid.empty() || it == series_.end())
        return;  // a patient or study row
    const SeriesEntry& entry = it->second;
    onOpenSeries(entry.directories.size() == 1 ? *entry.directories.begin() : root_, uid);
}

}  // namespace lucent::viewer
