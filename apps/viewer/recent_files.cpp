#include "recent_files.h"

#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>

namespace lucent::viewer {

namespace {
constexpr const char* kKey = "recent/paths";
}

void RecentFiles::setStore(const QString& iniPath) {
    store_ = iniPath;
    paths_.clear();
    if (store_.isEmpty())
        return;
    const QSettings settings(store_, QSettings::IniFormat);
    paths_ = settings.value(kKey).toStringList().mid(0, kMax);
}

QString RecentFiles::defaultStore() {
    const QString folder = QStandardPaths::writableLocation(QStandardPaths::GenericConfigLocation);
    return folder.isEmpty() ? QString() : QDir(folder).filePath("lucent-view/recent.ini");
}

void RecentFiles::add(const QString& path) {
    // Absolute, so the entry opens from any working directory.
    const QString absolute = QFileInfo(path).absoluteFilePath();
    paths_.removeAll(absolute);
    paths_.prepend(absolute);
    while (paths_.size() > kMax) paths_.removeLast();
    save();
}

void RecentFiles::remove(const QString& path) {
    paths_.removeAll(path);
    save();
}

void RecentFiles::clear() {
    paths_.clear();
    save();
}

void RecentFiles::save() const {
    if (store_.isEmpty())
        return;
    QDir().mkpath(QFileInfo(store_).absolutePath());
    QSettings settings(store_, QSettings::IniFormat);
    settings.setValue(kKey, paths_);
    settings.sync();  // a crash later does not lose the list
}

}  // namespace lucent::viewer
