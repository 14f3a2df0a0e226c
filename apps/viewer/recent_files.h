// RecentFiles: the inputs last opened (newest first, at most kMax, no duplicates), kept in an
// INI file so File > Open recent lists them in the next session. Without a store (tests,
// headless use) the list lives in memory only.
#pragma once

#include <QString>
#include <QStringList>

namespace lucent::viewer {

class RecentFiles {
public:
    static constexpr int kMax = 10;

    // The INI file the list is read from now and written to on each change ("" = memory only).
    void setStore(const QString& iniPath);
    const QString& store() const { return store_; }
    // The default store: lucent-view/recent.ini in the user's configuration folder.
    static QString defaultStore();

    void add(const QString& path);
    void remove(const QString& path);
    void clear();
    const QStringList& paths() const { return paths_; }

private:
    void save() const;

    QString store_;
    QStringList paths_;
};

}  // namespace lucent::viewer
