// QTest suite for the viewer's loading, run under QT_QPA_PLATFORM=offscreen: one DICOM file
// opens its series, the series chooser keeps UIDs, scenes record the reader options, folder
// listing runs off the UI thread and is cancelled by a newer open, image stacks warn and take a
// geometry, large NIfTI.gz loads show progress, large volumes reslice on a worker. Oracles: the
// geometry of the volumes written here and mpr::reslice run directly.
#include <lucent/io/dicom.h>
#include <lucent/io/open.h>
#include <lucent/mpr/window_level.h>
#include <lucent/render/render_options.h>
#include <lucent/scene/scene_file.h>
#include <lucent/volume/phantom.h>

#include <QAbstractButton>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QImage>
#include <QListWidget>
#include <QProcess>
#include <QProgressBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QWheelEvent>
#include <QtTest>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;

namespace {

constexpr int kTimeoutMs = 120000;  // the machine is slow and shared: generous

std::shared_ptr<const Volume> phantom(Vec3i dims, double spacing) {
    HeadPhantomOptions o;
    o.dims = dims;
    o.spacingMm = {spacing, spacing, spacing};
    auto v = makeHeadPhantom(o);
    if (!v)
        qFatal("phantom: %s", v.error().describe().c_str());
    return std::make_shared<const Volume>(std::move(v).value());
}

std::shared_ptr<const Volume> phantom(std::int64_t n, double spacing) {
    return phantom(Vec3i{n, n, n}, spacing);
}

// Runs `act` on the next modal dialog once it is open (a nested event loop is running then).
void onNextModal(std::function<void(QWidget*)> act) {
    auto* timer = new QTimer;
    timer->setInterval(20);
    QObject::connect(timer, &QTimer::timeout, [timer, act] {
        if (QWidget* modal = QApplication::activeModalWidget()) {
            timer->stop();
            timer->deleteLater();
            act(modal);
        }
    });
    timer->start();
}

void expectWindow(ViewerWindow& w) {
    w.setErrorDialogsEnabled(false);
    w.resize(700, 520);
    w.show();
}

// Two series with identical labels (description, modality, images, size) in a/ and b/.
bool writeTwinSeries(const std::string& dir, const Volume& v) {
    return io::writeDicomSeries(v, dir + "/a").has_value() &&
           io::writeDicomSeries(v, dir + "/b").has_value();
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

class LoadingTest : public QObject {
    Q_OBJECT

private slots:
    // Defect 6: File > Open of one .dcm of a series reads the series (in its folder); the
    // single-file option reads the file alone.
    void oneDicomFileOpensItsSeries() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string dir = tmp.path().toStdString() + "/series";
        if (auto r = io::writeDicomSeries(*phantom(Vec3i{24, 20, 12}, 3.0), dir); !r)
            QSKIP(r.error().describe().c_str());
        const std::string file = dir + "/IM00005.dcm";
        QVERIFY(std::filesystem::exists(file));
        ViewerWindow w;
        expectWindow(w);
        QVERIFY2(w.openPath(file), w.lastError().c_str());
        QCOMPARE(w.volume()->dims().z, std::int64_t(12));
        bool noted = false;
        for (const auto& n : w.volume()->info().notes)
            noted = noted || n.find("series of 12 files") != std::string::npos;
        QVERIFY(noted);
        io::ReadOptions single;
        single.singleFile = true;
        w.openPathAsync(file, single);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading(), kTimeoutMs);
        QVERIFY2(w.volume(), w.lastError().c_str());
        QCOMPARE(w.volume()->dims().z, std::int64_t(1));
        QVERIFY(w.readOptions().singleFile);
    }

    // Defect 10: two series with the same label: the one picked (the second) is the one read.
    void seriesChooserKeepsTheUidOfTwinLabels() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string dir = tmp.path().toStdString();
        if (!writeTwinSeries(dir, *phantom(16, 6.0)))
            QSKIP("cannot write DICOM");
        auto listed = io::listDicomSeries(dir);
        QVERIFY(listed.has_value());
        QCOMPARE(listed->size(), std::size_t(2));
        ViewerWindow w;
        expectWindow(w);
        w.setSeriesChooser(ViewerWindow::dialogSeriesChooser(&w));
        bool picked = false;
        onNextModal([&](QWidget* modal) {
            auto* list = modal->findChild<QListWidget*>();
            if (list && list->count() == 2) {
                QCOMPARE(list->item(0)->text(), list->item(1)->text());  // the same label twice
                list->setCurrentRow(1);
                picked = true;
                static_cast<QDialog*>(modal)->accept();
            } else if (auto* d = qobject_cast<QDialog*>(modal)) {
                d->reject();  // not a list of the series: the test fails below
            }
        });
        w.openPathAsync(dir);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kTimeoutMs);
        QVERIFY(picked);
        QCOMPARE(QString::fromStdString(w.volume()->info().seriesInstanceUid),
                 QString::fromStdString((*listed)[1].seriesInstanceUid));
    }

    // Defect 10: the series read is in the scene; Load scene and `lucent render --scene` read it.
    void sceneRecordsTheSeriesAndLoadSceneReadsIt() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string dir = tmp.path().toStdString() + "/study";
        if (auto r = io::writeDicomSeries(*phantom(28, 5.0), dir + "/a"); !r)
            QSKIP(r.error().describe().c_str());
        QVERIFY(io::writeDicomSeries(*phantom(Vec3i{20, 20, 14}, 5.0), dir + "/b").has_value());
        auto listed = io::listDicomSeries(dir);
        QVERIFY(listed.has_value() && listed->size() == 2);
        const std::string smaller = (*listed)[1].seriesInstanceUid;  // 14 images (not the default)
        const std::string scenePath = tmp.path().toStdString() + "/scene.json";
        {
            ViewerWindow w;
            expectWindow(w);
            w.setSeriesChooser([&](const auto&) { return std::optional<std::string>(smaller); });
            w.openPathAsync(dir);
            QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kTimeoutMs);
            QCOMPARE(w.volume()->dims().z, std::int64_t(14));
            QVERIFY(w.saveScene(scenePath).has_value());
        }
        auto scene = scene::loadSceneFile(scenePath);
        QVERIFY(scene.has_value());
        QCOMPARE(QString::fromStdString(scene->readOptions.seriesUid.value_or("")),
                 QString::fromStdString(smaller));

        ViewerWindow w2;
        expectWindow(w2);
        QVERIFY2(w2.loadScene(scenePath).has_value(), w2.lastError().c_str());
        QCOMPARE(w2.volume()->dims().z, std::int64_t(14));
        QCOMPARE(QString::fromStdString(w2.volume()->info().seriesInstanceUid),
                 QString::fromStdString(smaller));

#ifdef LUCENT_CLI_PATH
        // The CLI reads the scene's series too: its render matches one of the 14-slice series
        // in size (the 28-slice one is a 140 mm cube, this one 70 mm deep).
        QProcess cli;
        const QString png = tmp.path() + "/cli.png";
        cli.start(LUCENT_CLI_PATH,
                  {"render", "--scene", QString::fromStdString(scenePath), "--size", "64x64",
                   "--save-scene", tmp.path() + "/again.json", "-o", png});
        QVERIFY(cli.waitForFinished(kTimeoutMs));
        QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
        const std::string again = slurp(tmp.path().toStdString() + "/again.json");
        QVERIFY2(again.find(smaller) != std::string::npos, again.c_str());
#endif
    }

    // Defect 11: a folder's series are listed on the loader thread (openPathAsync returns
    // before the chooser is asked), and a newer open cancels the listing in progress.
    void folderSeriesAreListedOffTheUiThreadAndANewerOpenWins() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string first = tmp.path().toStdString() + "/first";
        const std::string second = tmp.path().toStdString() + "/second";
        if (!writeTwinSeries(first, *phantom(20, 6.0)))
            QSKIP("cannot write DICOM");
        QVERIFY(writeTwinSeries(second, *phantom(12, 8.0)));
        auto secondSeries = io::listDicomSeries(second);
        QVERIFY(secondSeries.has_value() && secondSeries->size() == 2);
        ViewerWindow w;
        expectWindow(w);
        int asked = 0;
        std::vector<std::string> offered;
        w.setSeriesChooser(
            [&](const std::vector<io::DicomSeriesSummary>& series) -> std::optional<std::string> {
                ++asked;
                offered.clear();
                for (const auto& s : series) offered.push_back(s.seriesInstanceUid);
                return series.front().seriesInstanceUid;
            });
        w.openPathAsync(first);
        QCOMPARE(asked, 0);  // not listed on the UI thread
        QVERIFY(w.loading());
        w.openPathAsync(second);  // supersedes the first listing at once
        QCOMPARE(asked, 0);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kTimeoutMs);
        QCOMPARE(asked, 1);
        QCOMPARE(offered.size(), std::size_t(2));
        for (const auto& uid : offered) {
            QVERIFY(uid == (*secondSeries)[0].seriesInstanceUid ||
                    uid == (*secondSeries)[1].seriesInstanceUid);
        }
        QCOMPARE(w.volume()->dims().z, std::int64_t(12));
    }

    // Defect 7: an image stack opened without spacing shows the reader's warning in a bar with
    // "Edit geometry..."; the dialog's spacing and orientation reload the stack with them.
    void imageStackWarnsAndEditGeometryReloadsIt() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString dir = tmp.path() + "/stack";
        QVERIFY(QDir().mkpath(dir));
        for (int k = 0; k < 6; ++k) {
            QImage slice(20, 16, QImage::Format_Grayscale8);
            slice.fill(uchar(40 * k));
            QVERIFY(slice.save(QString("%1/slice%2.png").arg(dir).arg(k)));
        }
        ViewerWindow w;
        expectWindow(w);
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY2(w.openPath(dir.toStdString()), w.lastError().c_str());
        QVERIFY(w.warningBar()->isVisible());
        QVERIFY2(w.warningText().contains("1,1,1 mm"), qPrintable(w.warningText()));
        QVERIFY(w.editGeometryButton()->isVisible());
        onNextModal([](QWidget* modal) {
            modal->findChild<QDoubleSpinBox*>("spacingX")->setValue(0.5);
            modal->findChild<QDoubleSpinBox*>("spacingY")->setValue(0.75);
            modal->findChild<QDoubleSpinBox*>("spacingZ")->setValue(2.5);
            auto* orientation = modal->findChild<QComboBox*>("stackOrientation");
            orientation->setCurrentIndex(orientation->findData(QString("PIL")));
            static_cast<QDialog*>(modal)->accept();
        });
        QTest::mouseClick(w.editGeometryButton(), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume()->spacingMm().z == 2.5, kTimeoutMs);
        QCOMPARE(w.volume()->spacingMm().x, 0.5);
        QCOMPARE(w.volume()->spacingMm().y, 0.75);
        // PIL: the columns run posterior (+y in LPS), the rows inferior, the files left.
        QVERIFY(std::abs(w.volume()->direction().col(0).y - 1) < 1e-9);
        QVERIFY(std::abs(w.volume()->direction().col(1).z + 1) < 1e-9);
        QCOMPARE(QString::fromStdString(w.readOptions().stackOrientation), QString("PIL"));
        QVERIFY(!w.warningBar()->isVisible());  // the spacing is given now: no warning
    }

    // Defect 8: a .nii.gz load moves the progress bar (the inflate reports progress).
    void niftiGzLoadMovesTheProgressBar() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::string path = tmp.path().toStdString() + "/head.nii.gz";
        QVERIFY(io::writeVolume(*phantom(Vec3i{192, 192, 160}, 1.0), path)
                    .has_value());  // 11 MiB of int16
        ViewerWindow w;
        expectWindow(w);
        std::vector<int> seen;
        QObject::connect(w.progressBar(), &QProgressBar::valueChanged,
                         [&](int v) { seen.push_back(v); });
        w.openPathAsync(path);
        QTRY_VERIFY_WITH_TIMEOUT(!w.loading() && w.volume(), kTimeoutMs);
        const bool between =
            std::any_of(seen.begin(), seen.end(), [](int v) { return v > 0 && v < 100; });
        QVERIFY2(between, qPrintable(QString("progress values seen: %1").arg(seen.size())));
    }

    // Defect 8: a large volume's slice views reslice on a worker: the wheel returns before the
    // slice changes, a burst of notches is coalesced, and the slice shown at the end is the
    // newest one asked for.
    void largeVolumesResliceOnAWorkerNewestWins() {
        ViewerWindow w;
        expectWindow(w);
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        SliceView* sagittal = w.sagittalView();
        sagittal->setAsyncResliceVoxels(1);  // this small volume counts as large here
        auto volume = phantom(Vec3i{96, 128, 120}, 1.5);
        w.setVolume(volume, "phantom");
        QTRY_VERIFY_WITH_TIMEOUT(sagittal->sliceReady(), kTimeoutMs);
        const QImage before = sagittal->sliceImage();
        const int start = sagittal->sliceIndex();
        const int done0 = sagittal->reslicesDone();
        const QPointF centre(sagittal->width() / 2.0, sagittal->height() / 2.0);
        const int notches = 12;
        for (int i = 0; i < notches; ++i) {
            QWheelEvent e(centre, sagittal->mapToGlobal(centre), {}, {0, 120}, Qt::NoButton,
                          Qt::NoModifier, Qt::NoScrollPhase, false);
            QApplication::sendEvent(sagittal, &e);
        }
        QCOMPARE(sagittal->sliceIndex(), start + notches);  // the position follows at once
        QVERIFY(!sagittal->sliceReady());                   // the image follows from the worker
        QTRY_VERIFY_WITH_TIMEOUT(sagittal->sliceReady(), kTimeoutMs);
        QVERIFY(sagittal->reslicesDone() - done0 < notches);  // coalesced
        // The image shown is the newest slice, as mpr::reslice gives it.
        auto direct = mpr::reslice(
            *volume, mpr::Plane::standard(mpr::Orientation::Sagittal, sagittal->crosshair()));
        QVERIFY(direct.has_value());
        const auto gray = mpr::windowImage(*direct, sagittal->windowLevel());
        const QImage expected = QImage(gray.data(), direct->width, direct->height, direct->width,
                                       QImage::Format_Grayscale8)
                                    .copy();
        QCOMPARE(sagittal->sliceImage(), expected);
        QVERIFY(sagittal->sliceImage() != before);
    }
};

QTEST_MAIN(LoadingTest)
#include "loading_test.moc"
