// StudyBrowser: File > Browse DICOM folder. A patient / study / series tree of a folder's DICOM
// series with a thumbnail per series (its middle image under the modality's default window),
// the modality, series description, image count and size. The folder is scanned on a worker
// thread (StudyScanWorker) that streams the series into the tree as each sub-folder is done;
// Cancel, a new folder or closing the window stop it. A double-click (or Enter, or Load) on a
// series asks the owner to load it. Patient name, ID and birth date are shown in the tree only:
// never logged, printed or written to a file (scenes record the folder and series UID).
#pragma once

#include <QLabel>
#include <QPushButton>
#include <QTreeWidget>
#include <QWidget>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "study_scan_worker.h"

namespace lucent::viewer {

class StudyBrowser : public QWidget {
public:
    explicit StudyBrowser(QWidget* parent = nullptr);
    ~StudyBrowser() override;

    // Clears the tree and scans this folder (a scan in progress is cancelled).
    void browse(const std::filesystem::path& root);
    void cancel();
    bool scanning() const { return scanning_; }
    const std::filesystem::path& root() const { return root_; }

    // The tree's columns; series items hold their UID under kUidRole.
    enum Column { NameColumn, ModalityColumn, ImagesColumn, SizeColumn };
    static constexpr int kUidRole = Qt::UserRole;
    QTreeWidget* tree() const { return tree_; }
    QLabel* statusLabel() const { return status_; }
    QPushButton* cancelButton() const { return cancel_; }
    QPushButton* loadButton() const { return load_; }
    // The series item of a UID (nullptr: not found yet), and how many series are listed.
    QTreeWidgetItem* seriesItem(const std::string& uid) const;
    int seriesCount() const { return int(series_.size()); }

    // The folder to read a series from (its own folder when all its files are in one, else
    // the browsed root) and its UID; called on double-click, Enter or Load.
    std::function<void(const std::filesystem::path& folder, const std::string& uid)> onOpenSeries;
    void openSeries(QTreeWidgetItem* item);

private:
    struct SeriesEntry {
        QTreeWidgetItem* item = nullptr;
        std::set<std::filesystem::path> directories;
        int images = 0;
    };
    void add(ScannedSeries series);
    void finished(bool cancelled, int directories);
    QTreeWidgetItem* patientItem(const io::DicomSeriesSummary& s);
    QTreeWidgetItem* studyItem(QTreeWidgetItem* patient, const io::DicomSeriesSummary& s);

    std::filesystem::path root_;
    std::uint64_t generation_ = 0;
    bool scanning_ = false;
    QLabel* folder_ = nullptr;
    QLabel* status_ = nullptr;
    QPushButton* cancel_ = nullptr;
    QPushButton* load_ = nullptr;
    QTreeWidget* tree_ = nullptr;
    std::map<std::string, QTreeWidgetItem*> patients_;  // by ID and name
    std::map<std::string, QTreeWidgetItem*> studies_;   // by study UID (and patient)
    std::map<std::string, SeriesEntry> series_;         // by series UID
    std::unique_ptr<StudyScanWorker> worker_;           // last: stopped first
};

}  // namespace lucent::viewer
