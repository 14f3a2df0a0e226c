// QTest suite for the study browser, the preset gallery and oblique MPR, run under
// QT_QPA_PLATFORM=offscreen and driven as a user does (menu actions, double-clicks on the
// tree, clicks on the gallery, Ctrl+drags in the slice views):
// - the browser lists the shared multi-series folder's series under their patient and study
//   with the image counts of an independent count of the files, thumbnails, a double-click
//   loads the series (recorded in the scene, with no patient field in it), Cancel and a new
//   folder stop a scan;
// - the gallery renders one thumbnail per preset of the modality on its worker, all different,
//   and a click sets that preset;
// - a quarter turn about the axial normal makes the coronal view show what the sagittal view
//   showed (the library's reslice of that plane), the planes stay orthogonal, and reset works;
// - a large ROI is measured on the worker: the row says "measuring ..." until the values,
//   those of roiStats, arrive.
#include <lucent/io/dicom.h>
#include <lucent/mpr/reslice.h>
#include <lucent/mpr/window_level.h>
#include <lucent/transfer/presets.h>
#include <lucent/volume/phantom.h>

#include <QDir>
#include <QDirIterator>
#include <QElapsedTimer>
#include <QFile>
#include <QMenuBar>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "measurement_table.h"
#include "oblique_mpr.h"
#include "preset_gallery.h"
#include "study_browser.h"
#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

// Unequal sides: the coronal and sagittal slices differ in shape.
std::shared_ptr<const Volume> unequalSidesPhantom() {
    return smallHeadPhantom({40, 52, 36});
}

std::string sharedData(const std::string& relative) {
    const char* env = std::getenv("LUCENT_DATA_DIR");
    const std::string dir = env && *env ? env : LUCENT_DEFAULT_DATA_DIR;
    return dir + "/" + relative;
}

const char* const kMultiSeries = "dicom_robustness/pydicom_test_files/dicomdirtests";
const char* const kPhilipsCt = "ct_head_phantom_philips_1mm_dicom";

// A Ctrl+left-drag through the given points.
void ctrlDrag(QWidget* w, const std::vector<QPointF>& points) {
    sendMouse(w, QEvent::MouseButtonPress, points.front(), Qt::LeftButton, Qt::LeftButton,
              Qt::ControlModifier);
    for (std::size_t i = 1; i < points.size(); ++i)
        sendMouse(w, QEvent::MouseMove, points[i], Qt::NoButton, Qt::LeftButton,
                  Qt::ControlModifier);
    sendMouse(w, QEvent::MouseButtonRelease, points.back(), Qt::LeftButton, Qt::NoButton,
              Qt::ControlModifier);
}

// With LUCENT_VIEWER_SHOTS set, the widget as shown goes to that folder as a PNG (to look at).
void saveShot(QWidget* w, const QString& name) {
    const QString dir = qEnvironmentVariable("LUCENT_VIEWER_SHOTS");
    if (!dir.isEmpty())
        w->grab().save(dir + "/" + name + ".png");
}

struct Window {
    ViewerWindow w;
    Window() {
        w.setErrorDialogsEnabled(false);
        w.resize(1300, 900);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
    }
};

// Every series item of the tree (depth 2: patient, study, series).
std::vector<QTreeWidgetItem*> seriesItems(QTreeWidget* tree) {
    std::vector<QTreeWidgetItem*> out;
    for (int p = 0; p < tree->topLevelItemCount(); ++p) {
        QTreeWidgetItem* patient = tree->topLevelItem(p);
        for (int s = 0; s < patient->childCount(); ++s) {
            QTreeWidgetItem* study = patient->child(s);
            for (int i = 0; i < study->childCount(); ++i) out.push_back(study->child(i));
        }
    }
    return out;
}

// The independent count, without GDCM: every file's SeriesInstanceUID (0020,000E) found by
// its tag bytes (little endian, explicit "UI" or implicit VR), for the files that hold
// PixelData (7FE0,0010); DICOMDIR files are not images. Images per series UID.
std::map<QString, int> imagesPerSeries(const QString& root) {
    std::map<QString, int> counts;
    QDirIterator it(root, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        QFile f(it.next());
        if (QFileInfo(f).fileName().toUpper().startsWith("DICOMDIR") ||
            !f.open(QIODevice::ReadOnly))
            continue;
        const QByteArray bytes = f.readAll();
        const qsizetype tag = bytes.indexOf(QByteArray("\x20\x00\x0e\x00", 4));
        if (tag < 0 || bytes.indexOf(QByteArray("\xe0\x7f\x10\x00", 4)) < 0)
            continue;
        const auto u8 = [&](qsizetype at) { return unsigned(std::uint8_t(bytes[at])); };
        qsizetype length = 0;
        qsizetype value = 0;
        if (bytes.mid(tag + 4, 2) == "UI") {
            length = qsizetype(u8(tag + 6) | u8(tag + 7) << 8);
            value = tag + 8;
        } else {
            length = qsizetype(u8(tag + 4) | u8(tag + 5) << 8 | u8(tag + 6) << 16);
            value = tag + 8;
        }
        QByteArray uid = bytes.mid(value, length);
        while (uid.endsWith('\0') || uid.endsWith(' ')) uid.chop(1);
        ++counts[QString::fromLatin1(uid)];
    }
    return counts;
}

// Images per series UID as the tree lists them.
std::map<QString, int> listedPerSeries(QTreeWidget* tree) {
    std::map<QString, int> counts;
    for (QTreeWidgetItem* item : seriesItems(tree)) {
        counts[item->data(StudyBrowser::NameColumn, StudyBrowser::kUidRole).toString()] =
            item->text(StudyBrowser::ImagesColumn).toInt();
    }
    return counts;
}

}  // namespace

class BrowseTest : public QObject {
    Q_OBJECT

private slots:
    void browserListsTheSeriesOfAMultiSeriesFolder() {
        const QString root = QString::fromStdString(sharedData(kMultiSeries));
        if (!QDir(root).exists())
            QSKIP("shared data dicomdirtests not present");
        Window win;
        QVERIFY(menuAction(win.w, "Browse DICOM folder") != nullptr);
        win.w.browseDicomFolder(root.toStdString());
        StudyBrowser* browser = win.w.studyBrowser();
        QVERIFY(browser->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(!browser->scanning(), kTimeoutMs);
        const auto items = seriesItems(browser->tree());
        QCOMPARE(int(items.size()), browser->seriesCount());
        for (QTreeWidgetItem* item : items) {
            QVERIFY(
                !item->data(StudyBrowser::NameColumn, StudyBrowser::kUidRole).toString().isEmpty());
            QVERIFY2(!item->icon(StudyBrowser::NameColumn).isNull(),
                     qPrintable(item->text(StudyBrowser::NameColumn)));
            QVERIFY(!item->text(StudyBrowser::ModalityColumn).isEmpty());
        }
        const auto expected = imagesPerSeries(root);
        const auto listed = listedPerSeries(browser->tree());
        QVERIFY(expected.size() >= 10);
        QCOMPARE(listed.size(), expected.size());
        for (const auto& [uid, n] : expected) {
            QVERIFY2(listed.count(uid), qPrintable(uid));
            QCOMPARE(listed.at(uid), n);
        }
        QVERIFY2(browser->statusLabel()->text().contains(QString("%1 series").arg(items.size())),
                 qPrintable(browser->statusLabel()->text()));
        // Grouped: more than one patient, each with its studies.
        QVERIFY(browser->tree()->topLevelItemCount() >= 2);
        saveShot(browser, "study_browser");
    }

    void thumbnailIsTheMiddleImageWindowed() {
        const std::string dir = sharedData(kPhilipsCt);
        if (!QDir(QString::fromStdString(dir)).exists())
            QSKIP("shared data ct_head_phantom_philips_1mm_dicom not present");
        auto listed = io::listDicomSeries(dir);
        QVERIFY(listed && listed->size() == 1);
        const io::DicomSeriesSummary& s = listed->front();
        QCOMPARE(s.imageCount, 140);
        // The middle of 140 slices sorted along z (IPP z 694.21 .. 833.21 in 1 mm steps).
        io::ReadOptions one;
        one.singleFile = true;
        auto middle = io::readDicom(s.middleFile, one);
        QVERIFY(middle);
        auto series = io::readDicom(dir);
        QVERIFY(series);
        // Within half a slice of the stack's centre (140 slices: between the 70th and 71st).
        const double z = middle->originMm().z;
        const double centre = (series->worldFromIndex().apply({0, 0, 0}).z +
                               series->worldFromIndex().apply({0, 0, 139}).z) /
                              2;
        QVERIFY2(std::abs(z - centre) <= 0.5 + 1e-3, qPrintable(QString::number(z)));
        // CT: W400 L40, so air is black and the shell white.
        const QImage t = StudyScanWorker::thumbnail(s);
        QCOMPARE(t.width(), StudyScanWorker::kThumbnailSide);
        QCOMPARE(t.height(), StudyScanWorker::kThumbnailSide);
        QCOMPARE(qGray(t.pixel(0, 0)), 0);
        int white = 0;
        for (int y = 0; y < t.height(); ++y)
            for (int x = 0; x < t.width(); ++x) white += qGray(t.pixel(x, y)) == 255;
        QVERIFY(white > 50);
        if (!qEnvironmentVariable("LUCENT_VIEWER_SHOTS").isEmpty())
            t.save(qEnvironmentVariable("LUCENT_VIEWER_SHOTS") + "/thumbnail_philips_ct.png");
        QVERIFY(s.patientFields.empty());  // not asked for
    }

    void doubleClickLoadsTheSeriesAndScenesHoldNoPatientFields() {
        const QString root = QString::fromStdString(sharedData(kMultiSeries));
        if (!QDir(root).exists())
            QSKIP("shared data dicomdirtests not present");
        Window win;
        win.w.browseDicomFolder(root.toStdString());
        StudyBrowser* browser = win.w.studyBrowser();
        QTRY_VERIFY_WITH_TIMEOUT(!browser->scanning(), kTimeoutMs);
        // The series with most images that is not the first the chooser would pick anyway.
        auto items = seriesItems(browser->tree());
        QVERIFY(items.size() >= 2);
        std::sort(items.begin(), items.end(), [](auto* a, auto* b) {
            return a->text(StudyBrowser::ImagesColumn).toInt() >
                   b->text(StudyBrowser::ImagesColumn).toInt();
        });
        QTreeWidgetItem* item = items[1];
        const int images = item->text(StudyBrowser::ImagesColumn).toInt();
        const QString uid = item->data(StudyBrowser::NameColumn, StudyBrowser::kUidRole).toString();
        QVERIFY(QTest::qWaitForWindowExposed(browser));
        browser->tree()->scrollToItem(item);
        const QRect r = browser->tree()->visualItemRect(item);
        QVERIFY(r.isValid());
        // A double-click as the platform sends it: a click, then the second press.
        QTest::mouseClick(browser->tree()->viewport(), Qt::LeftButton, {}, r.center());
        QTest::mouseDClick(browser->tree()->viewport(), Qt::LeftButton, {}, r.center());
        QVERIFY(win.w.loading());
        QTRY_VERIFY_WITH_TIMEOUT(!win.w.loading(), kTimeoutMs);
        QVERIFY2(win.w.lastError().empty(), win.w.lastError().c_str());
        QVERIFY(win.w.volume());
        QCOMPARE(QString::fromStdString(win.w.volume()->info().seriesInstanceUid), uid);
        QCOMPARE(win.w.volume()->dims().z, images);
        QCOMPARE(QString::fromStdString(win.w.readOptions().seriesUid.value_or("")), uid);
        // The scene records the series, never the patient shown in the tree.
        QTemporaryDir tmp;
        const std::string scene = tmp.path().toStdString() + "/s.json";
        QVERIFY(win.w.saveScene(scene));
        QFile f(QString::fromStdString(scene));
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(f.readAll());
        QVERIFY(text.contains(uid));
        QTreeWidgetItem* patient = item->parent()->parent();
        const QString shown = patient->text(StudyBrowser::NameColumn);
        const QString name = shown.section("  ", 0, 0);
        QVERIFY(!name.isEmpty());
        if (name != "(no name)")
            QVERIFY2(!text.contains(name), qPrintable(name));
        const QString id = shown.section("(ID ", 1, 1).section(')', 0, 0);
        if (id.size() >= 4)
            QVERIFY2(!text.contains("\"" + id + "\""), qPrintable(id));
    }

    void cancelAndANewFolderStopTheScan() {
        const QString big = QString::fromStdString(sharedData(kPhilipsCt));
        const QString multi = QString::fromStdString(sharedData(kMultiSeries));
        if (!QDir(big).exists() || !QDir(multi).exists())
            QSKIP("shared data not present");
        Window win;
        win.w.browseDicomFolder(big.toStdString());
        StudyBrowser* browser = win.w.studyBrowser();
        QVERIFY(browser->scanning());
        QVERIFY(browser->cancelButton()->isEnabled());
        QTest::mouseClick(browser->cancelButton(), Qt::LeftButton);
        QVERIFY(!browser->scanning());
        QVERIFY2(browser->statusLabel()->text().contains("cancelled"),
                 qPrintable(browser->statusLabel()->text()));
        const int listed = browser->seriesCount();
        QTest::qWait(1500);  // the worker's late results are dropped
        QCOMPARE(browser->seriesCount(), listed);
        // The whole folder (143 files, one series, 140 headers and a thumbnail).
        QElapsedTimer scanTimer;
        scanTimer.start();
        win.w.browseDicomFolder(big.toStdString());
        QTRY_VERIFY_WITH_TIMEOUT(!browser->scanning(), kTimeoutMs);
        qInfo("browser: %s scanned in %lld ms wall", kPhilipsCt,
              static_cast<long long>(scanTimer.elapsed()));
        QCOMPARE(browser->seriesCount(), 1);
        QCOMPARE(seriesItems(browser->tree())[0]->text(StudyBrowser::ImagesColumn), QString("140"));
        // A new folder while one is scanned: only the new folder's series end up listed.
        win.w.browseDicomFolder(big.toStdString());
        win.w.browseDicomFolder(multi.toStdString());
        QTRY_VERIFY_WITH_TIMEOUT(!browser->scanning(), kTimeoutMs);
        for (QTreeWidgetItem* item : seriesItems(browser->tree()))
            QVERIFY(item->text(StudyBrowser::ImagesColumn).toInt() < 140);
        QCOMPARE(listedPerSeries(browser->tree()), imagesPerSeries(multi));
        // A path that is no folder: one line says so, nothing is listed.
        win.w.browseDicomFolder("/nonexistent/lucent-browse");
        QVERIFY(!browser->scanning());
        QCOMPARE(browser->seriesCount(), 0);
        QVERIFY(browser->statusLabel()->text().startsWith("not a folder: /nonexistent"));
        // A folder without DICOM files: scanned, and said.
        QTemporaryDir empty;
        win.w.browseDicomFolder(empty.path().toStdString());
        QTRY_VERIFY_WITH_TIMEOUT(!browser->scanning(), kTimeoutMs);
        QVERIFY2(browser->statusLabel()->text().contains("no DICOM images"),
                 qPrintable(browser->statusLabel()->text()));
    }

    void galleryRendersEachPresetAndAClickAppliesIt() {
        Window win;
        win.w.setVolume(unequalSidesPhantom(), "phantom");
        QVERIFY(menuAction(win.w, "Preset gallery") != nullptr);
        menuAction(win.w, "Preset gallery")->trigger();
        PresetGallery* gallery = win.w.presetGallery();
        QVERIFY(gallery->isVisible());
        // On the worker: the call returned before the thumbnails were rendered.
        QVERIFY(gallery->rendering());
        QElapsedTimer galleryTimer;
        galleryTimer.start();
        QTRY_VERIFY_WITH_TIMEOUT(!gallery->rendering(), kTimeoutMs);
        qInfo("gallery: 8 thumbnails in %lld ms wall (the last one %.1f ms)",
              static_cast<long long>(galleryTimer.elapsed()), gallery->lastRenderMs());
        const auto presets = PresetGallery::presetsFor("CT");
        QCOMPARE(gallery->list()->count(), int(presets.size()));
        QVERIFY(presets.size() >= 3);
        for (const auto& p : presets) {
            QVERIFY2(p.rfind("ct-", 0) == 0 || p == "generic", p.c_str());
            QVERIFY2(!gallery->thumbnail(p).isNull(), p.c_str());
            QCOMPARE(gallery->thumbnail(p).size(),
                     QSize(PresetGallery::kSide, PresetGallery::kSide));
        }
        for (std::size_t a = 0; a < presets.size(); ++a)
            for (std::size_t b = a + 1; b < presets.size(); ++b)
                QVERIFY2(gallery->thumbnail(presets[a]) != gallery->thumbnail(presets[b]),
                         (presets[a] + " = " + presets[b]).c_str());
        saveShot(gallery, "preset_gallery");
        // A click on ct-bone sets that preset in the panel and the 3D view.
        const std::string pick = "ct-bone";
        QListWidgetItem* item = nullptr;
        for (int i = 0; i < gallery->list()->count(); ++i) {
            if (gallery->list()->item(i)->text().toStdString() == pick)
                item = gallery->list()->item(i);
        }
        QVERIFY(item);
        gallery->list()->scrollToItem(item);
        QTest::mouseClick(gallery->list()->viewport(), Qt::LeftButton, {},
                          gallery->list()->visualItemRect(item).center());
        QCOMPARE(win.w.presetBox()->currentData().toString().toStdString(), pick);
        QCOMPARE(win.w.renderView()->baseOptions().preset, pick);
    }

    void galleryOfTheSharedCt() {
        const std::string dir = sharedData(kPhilipsCt);
        if (!QDir(QString::fromStdString(dir)).exists())
            QSKIP("shared data ct_head_phantom_philips_1mm_dicom not present");
        Window win;
        QVERIFY(win.w.openPath(dir));
        QElapsedTimer t;
        t.start();
        win.w.showPresetGallery();
        const double uiMs = double(t.nsecsElapsed()) / 1e6;
        PresetGallery* gallery = win.w.presetGallery();
        QVERIFY(gallery->rendering());
        QTRY_VERIFY_WITH_TIMEOUT(!gallery->rendering(), kTimeoutMs);
        qInfo(
            "gallery of the shared CT: showPresetGallery %.2f ms on the UI thread, %d thumbnails "
            "in %lld ms on the worker",
            uiMs, gallery->list()->count(), static_cast<long long>(t.elapsed()));
        for (int i = 0; i < gallery->list()->count(); ++i)
            QVERIFY(!gallery->thumbnail(gallery->list()->item(i)->text().toStdString()).isNull());
        saveShot(gallery, "preset_gallery_ct");
        // Again with the window open (a new volume refreshes it this way): the list only.
        t.restart();
        win.w.showPresetGallery();
        qInfo("again: %.2f ms on the UI thread", double(t.nsecsElapsed()) / 1e6);
        QVERIFY(gallery->rendering());
        QTRY_VERIFY_WITH_TIMEOUT(!gallery->rendering(), kTimeoutMs);
    }

    void galleryOffersEveryPresetForAnUnknownModality() {
        const auto all = transfer::presetNames();
        QCOMPARE(PresetGallery::presetsFor("").size(), all.size());
        QCOMPARE(PresetGallery::presetsFor("PT").size(), all.size());
        for (const auto& p : PresetGallery::presetsFor("MR"))
            QVERIFY(p.rfind("mr-", 0) == 0 || p == "generic");
    }

    void quarterTurnAboutTheAxialNormalShowsTheSagittalInTheCoronalView() {
        Window win;
        auto volume = unequalSidesPhantom();
        win.w.setVolume(volume, "phantom");
        SliceView* axial = win.w.axialView();
        SliceView* coronal = win.w.coronalView();
        SliceView* sagittal = win.w.sagittalView();
        for (auto* v : {axial, coronal, sagittal}) QTRY_VERIFY(v->sliceReady());
        const QImage sagittalBefore = sagittal->sliceImage().copy();
        QVERIFY(!sagittalBefore.isNull());
        QVERIFY(coronal->sliceImage().size() != sagittalBefore.size());
        // Ctrl+drag a quarter turn counter-clockwise on screen about the crosshair.
        const QPointF c = axial->crosshairWidgetPos();
        ctrlDrag(axial, {c + QPointF(60, 0), c + QPointF(0, -60)});
        QTRY_VERIFY(coronal->sliceReady());
        const mpr::Plane p = coronal->plane();
        const mpr::Plane sag =
            mpr::Plane::standard(mpr::Orientation::Sagittal, coronal->crosshair());
        QCOMPARE(p.u, sag.u);
        QCOMPARE(p.v, sag.v);
        QCOMPARE(p.normal, sag.normal);
        // The three planes stay orthogonal.
        QVERIFY(std::abs(dot(axial->plane().normal, coronal->plane().normal)) < 1e-12);
        QVERIFY(std::abs(dot(axial->plane().normal, sagittal->plane().normal)) < 1e-12);
        QVERIFY(std::abs(dot(coronal->plane().normal, sagittal->plane().normal)) < 1e-12);
        // The coronal view shows what the sagittal showed: the library's reslice of that plane.
        auto expected = mpr::reslice(*volume, sag);
        QVERIFY(expected);
        const auto gray = mpr::windowImage(*expected, coronal->windowLevel());
        const QImage shown = coronal->sliceImage();
        QCOMPARE(shown.size(), QSize(expected->width, expected->height));
        int differing = 0;
        for (int y = 0; y < shown.height(); ++y)
            for (int x = 0; x < shown.width(); ++x)
                differing += shown.constScanLine(y)[x] != gray[std::size_t(y * shown.width() + x)];
        QCOMPARE(differing, 0);
        QVERIFY(shown == sagittalBefore);
        saveShot(&win.w, "oblique_quarter_turn");
        // Reset: the standard coronal plane again.
        QAction* reset = menuAction(win.w, "Reset slice rotation");
        QVERIFY(reset);
        reset->trigger();
        QTRY_VERIFY(coronal->sliceReady());
        QCOMPARE(coronal->plane().normal,
                 mpr::Plane::standard(mpr::Orientation::Coronal, coronal->crosshair()).normal);
        QVERIFY(isIdentity(axial->rotation()));
    }

    void largeRoiStatisticsAreTakenOnTheWorker();

    void aDragTurnsTheOtherPlanesAboutTheCrosshair() {
        Window win;
        auto volume = unequalSidesPhantom();
        win.w.setVolume(volume, "phantom");
        SliceView* axial = win.w.axialView();
        SliceView* sagittal = win.w.sagittalView();
        const Vec3d crosshair = axial->crosshair();
        // A 30 degree arc clockwise on screen in the sagittal view, in small steps.
        const QPointF c = sagittal->crosshairWidgetPos();
        std::vector<QPointF> arc;
        for (int i = 0; i <= 6; ++i) {
            const double a = i * (std::numbers::pi / 6) / 6;
            arc.push_back(c + 50 * QPointF(std::cos(a), std::sin(a)));
        }
        ctrlDrag(sagittal, arc);
        QTRY_VERIFY(axial->sliceReady());
        QTest::qWait(50);
        saveShot(&win.w, "oblique_30deg");
        // The sagittal plane is the same plane; the axial one tilted about the x axis by
        // about 30 degrees; the crosshair did not move.
        QVERIFY(std::abs(std::abs(dot(sagittal->plane().normal, Vec3d{1, 0, 0})) - 1) < 1e-9);
        const double tilt = std::acos(std::abs(dot(axial->plane().normal, Vec3d{0, 0, 1}))) * 180 /
                            std::numbers::pi;
        QVERIFY2(tilt > 20 && tilt < 40, qPrintable(QString::number(tilt)));
        QCOMPARE(axial->crosshair(), crosshair);
        // Scrolling an oblique view moves along its normal.
        axial->scrollSlices(2);
        const Vec3d moved = axial->crosshair() - crosshair;
        QVERIFY(std::abs(std::abs(dot(normalize(moved), axial->plane().normal)) - 1) < 1e-9);
        // A new volume starts with the standard planes.
        win.w.setVolume(unequalSidesPhantom(), "again");
        QVERIFY(isIdentity(axial->rotation()));
        QVERIFY(isIdentity(sagittal->rotation()));
    }
};

void BrowseTest::largeRoiStatisticsAreTakenOnTheWorker() {
    HeadPhantomOptions o;
    o.dims = {1024, 1024, 3};
    o.spacingMm = {0.25, 0.25, 1};
    auto volume = std::make_shared<const Volume>(makeHeadPhantom(o).value());
    Window win;
    win.w.setVolume(volume, "large");
    SliceView* axial = win.w.axialView();
    QTRY_VERIFY(axial->sliceReady());
    win.w.setMeasureTool(MeasureTool::Rectangle);
    const auto at = [&](double i, double j) { return volume->worldFromIndex().apply({i, j, 1}); };
    const QPointF a = axial->widgetPosOf(at(40, 40));
    const QPointF b = axial->widgetPosOf(at(980, 980));
    QElapsedTimer t;
    t.start();
    sendMouse(axial, QEvent::MouseButtonPress, a, Qt::LeftButton, Qt::LeftButton);
    sendMouse(axial, QEvent::MouseMove, b, Qt::NoButton, Qt::LeftButton);
    sendMouse(axial, QEvent::MouseButtonRelease, b, Qt::LeftButton, Qt::NoButton);
    const double releaseMs = double(t.nsecsElapsed()) / 1e6;
    QCOMPARE(int(win.w.measurements().size()), 1);
    QVERIFY(win.w.measurementsPending());
    QCOMPARE(QString::fromStdString(win.w.measurements()[0].error), QString("measuring ..."));
    QTRY_VERIFY_WITH_TIMEOUT(!win.w.measurementsPending(), kTimeoutMs);
    const MeasuredItem& item = win.w.measurements()[0];
    QVERIFY2(item.stats.has_value(), item.error.c_str());
    // The same values as on the UI thread, which takes this long:
    t.restart();
    auto direct = roiStats(*volume, item.measurement);
    const double directMs = double(t.nsecsElapsed()) / 1e6;
    QVERIFY(direct);
    QVERIFY(direct->voxels > 700000);
    QCOMPARE(item.stats->voxels, direct->voxels);
    QCOMPARE(item.stats->mean, direct->mean);
    QCOMPARE(item.stats->stdDev, direct->stdDev);
    QCOMPARE(item.stats->max, direct->max);
    qInfo("ROI of %lld voxels: press-move-release %.2f ms on the UI thread, roiStats %.2f ms",
          static_cast<long long>(direct->voxels), releaseMs, directMs);
    // The table shows the values, not "measuring".
    QVERIFY(!QString::fromStdString(valueText(item)).contains("measuring"));
}

QTEST_MAIN(BrowseTest)
#include "browse_test.moc"
