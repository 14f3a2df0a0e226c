// ViewerWindow's study browser (File > Browse DICOM folder): the window, created on first use,
// loads the series double-clicked as the series picker does (the UID in the read options, so
// scenes record it).
#include <QFileDialog>

#include "study_browser.h"
#include "viewer_window.h"

namespace lucent::viewer {

StudyBrowser* ViewerWindow::studyBrowser() {
    if (!studyBrowser_) {
        studyBrowser_ = new StudyBrowser(this);
        studyBrowser_->onOpenSeries = [this](const std::filesystem::path& folder,
                                             const std::string& uid) {
            io::ReadOptions options;
            options.seriesUid = uid;
            openPathAsync(folder, options);
        };
    }
    return studyBrowser_;
}

void ViewerWindow::browseDicomFolder(const std::filesystem::path& root) {
    StudyBrowser* browser = studyBrowser();
    browser->show();
    browser->raise();
    browser->browse(root);
}

void ViewerWindow::browseDicomDialog() {
    const QString dir = QFileDialog::getExistingDirectory(this, "Browse a DICOM folder");
    if (!dir.isEmpty())
        browseDicomFolder(dir.toStdString());
}

}  // namespace lucent::viewer
