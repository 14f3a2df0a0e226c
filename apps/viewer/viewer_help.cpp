// ViewerWindow's File > Open recent, Help > Keyboard shortcuts and the F12 screenshot.
#include <QDateTime>
#include <QDir>
#include <QFileInfo>
#include <QMenuBar>
#include <QMessageBox>
#include <QStandardPaths>
#include <QStatusBar>

#include "viewer_window.h"

namespace lucent::viewer {

void ViewerWindow::buildRecentMenu(QMenu* file) {
    recentMenu_ = file->addMenu("Open &recent");
    rebuildRecentMenu();
}

void ViewerWindow::setRecentFilesStore(const QString& iniPath) {
    recent_.setStore(iniPath);
    rebuildRecentMenu();
}

void ViewerWindow::rebuildRecentMenu() {
    if (!recentMenu_)
        return;
    recentMenu_->clear();
    for (const QString& path : recent_.paths()) {
        recentMenu_->addAction(path, this, [this, path] {
            if (!QFileInfo::exists(path)) {
                recent_.remove(path);
                rebuildRecentMenu();
                showError(path.toStdString() + ": no longer exists (removed from the recent list)");
                return;
            }
            openPathAsync(path.toStdString());
        });
    }
    if (recent_.paths().isEmpty()) {
        recentMenu_->addAction("(none)")->setEnabled(false);
        return;
    }
    recentMenu_->addSeparator();
    recentMenu_->addAction("Clear the list", this, [this] {
        recent_.clear();
        rebuildRecentMenu();
    });
}

QString ViewerWindow::shortcutsText() {
    const char* rows[][2] = {
        {"Ctrl+O", "open a file (a DICOM file opens its series)"},
        {"Ctrl+Q", "quit"},
        {"F1", "this list"},
        {"F11", "maximise / restore the view under the mouse"},
        {"F12", "screenshot of the window to the screenshot folder"},
        {"Ctrl+1 .. Ctrl+4", "layout: 2x2, 1x3, 3D only, one slice"},
        {"Ctrl+Z", "undo (appearance, crop, 3D view)"},
        {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
        {"F", "fly mode (virtual endoscopy) on / off"},
        {"3D: left drag", "orbit"},
        {"3D: wheel, right drag", "zoom"},
        {"3D: middle drag, Shift+left drag", "pan"},
        {"3D: double-click", "reset the view"},
        {"3D / slices: left drag on a crop handle / edge", "move that face of the crop box"},
        {"Slices: wheel, Up/Down, Left/Right", "one slice back / forward"},
        {"Slices: Page Up / Page Down", "ten slices"},
        {"Slices: left click / drag", "move the crosshair (or draw with the measuring tool)"},
        {"Slices: right drag", "window (horizontal) and level (vertical)"},
        {"Slices: Ctrl+wheel", "zoom about the pointer"},
        {"Slices: Ctrl+left drag", "turn the three planes about the crosshair (oblique MPR)"},
        {"Slices: middle drag, Shift+left drag", "pan"},
        {"Slices: R", "reset zoom and pan"},
        {"Slices: Space", "cine: play / stop through the slices"},
        {"Slices: Escape", "drop the measurement being drawn"},
        {"Slices: double-click", "maximise / restore"},
        {"Fly: W/S, A/D, Q/E (Shift: x5)", "forward/back, strafe, up/down"},
        {"Fly: Page Down / Page Up, Home / End", "next / previous / first / last path frame"},
    };
    QString html = "<table cellspacing='0' cellpadding='3'>";
    for (const auto& row : rows)
        html += QString("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(row[0], row[1]);
    return html + "</table>";
}

void ViewerWindow::showShortcuts() {
    if (!shortcutsBox_) {
        shortcutsBox_ = new QMessageBox(QMessageBox::Information, "Keyboard shortcuts",
                                        shortcutsText(), QMessageBox::Close, this);
        shortcutsBox_->setTextFormat(Qt::RichText);
        shortcutsBox_->setModal(false);
    }
    shortcutsBox_->show();
    shortcutsBox_->raise();
}

void ViewerWindow::buildHelpMenu() {
    auto* help = menuBar()->addMenu("&Help");
    help->addAction("&Keyboard shortcuts", QKeySequence(Qt::Key_F1), this,
                    [this] { showShortcuts(); });
    help->addAction("&About Lucent", this, [this] {
        QMessageBox::about(this, "About Lucent",
                           "Lucent: a CPU volume renderer and viewer for CT, MR and ultrasound.");
    });
}

Result<std::filesystem::path> ViewerWindow::quickScreenshot() {
    QString folder = screenshotFolder_;
    if (folder.isEmpty())
        folder = QStandardPaths::writableLocation(QStandardPaths::PicturesLocation);
    if (folder.isEmpty() || !QFileInfo(folder).isDir())
        folder = QDir::currentPath();
    const QDir dir(folder);
    const QString stem = "lucent-" + QDateTime::currentDateTime().toString("yyyyMMdd-hhmmss");
    QString name = stem + ".png";
    for (int n = 2; dir.exists(name); ++n) name = QString("%1-%2.png").arg(stem).arg(n);
    const std::filesystem::path path = dir.filePath(name).toStdString();
    LUCENT_TRY(saveScreenshot(path, Screenshot::Window));
    return path;
}

void ViewerWindow::quickScreenshotAction() {
    const auto saved = quickScreenshot();
    if (!saved) {
        showError(saved.error().describe());
        return;
    }
    statusBar()->showMessage(QString("screenshot: %1").arg(QString::fromStdString(saved->string())),
                             6000);
}

}  // namespace lucent::viewer
