// QTest suite for the bigger transfer-function editor, run under QT_QPA_PLATFORM=offscreen
// and driven as a user does: Enlarge (the editor moves into a resizable dock window and back),
// a point pressed and its numbers typed (Enter applies), the cursor over the plot (the readout),
// the axis' ticks. Oracles: the point lands exactly at the typed value and opacity (clamped
// between its neighbours and to 0..1); the 3D frame follows; ticks are round numbers.
#include <lucent/volume/phantom.h>

#include <QDockWidget>
#include <QMouseEvent>
#include <QtTest>
#include <cmath>
#include <memory>

#include "tf_axis.h"
#include "viewer_test_util.h"
#include "viewer_window.h"

using namespace lucent;
using namespace lucent::viewer;
using namespace lucent::viewer::test;

namespace {

void click(QWidget* w, QPointF at) {
    sendMouse(w, QEvent::MouseButtonPress, at, Qt::LeftButton, Qt::LeftButton);
    sendMouse(w, QEvent::MouseButtonRelease, at, Qt::LeftButton, Qt::NoButton);
}

void typeInto(QDoubleSpinBox* spin, double value) {
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, QString::number(value, 'f', spin->decimals()));
    QTest::keyClick(spin, Qt::Key_Return);
}

struct Window {
    ViewerWindow w;
    Window() {
        w.setErrorDialogsEnabled(false);
        w.resize(1200, 850);
        w.show();
        if (!QTest::qWaitForWindowExposed(&w))
            qFatal("window not exposed");
        w.setVolume(smallHeadPhantom(), "phantom");
    }
};

}  // namespace

class TfEditorTest : public QObject {
    Q_OBJECT

private slots:
    void ticksAreRoundNumbers() {
        const auto hu = niceTicks(-1024, 3071, 8);
        QVERIFY(hu.size() >= 4 && hu.size() <= 9);
        for (double t : hu) QCOMPARE(std::fmod(t, 500.0), 0.0);
        QCOMPARE(hu.front(), -1000.0);
        const auto unit = niceTicks(0, 1, 5);
        QCOMPARE(unit.size(), std::size_t(6));
        QCOMPARE(tickLabel(unit[1], 0.2), QString("0.2"));
        QVERIFY(niceTicks(1, 1, 5).empty());
        QVERIFY(niceTicks(0, std::nan(""), 5).empty());
    }

    // Enlarge: the one editor moves into a dock window of 900 x 420, wider ticks; a drag there
    // edits the panel's curves; Back to the panel returns it, and closing the window does too.
    void enlargeMovesTheEditor() {
        Window t;
        TfEditorFrame* frame = t.w.appearancePanel()->tfEditorFrame();
        TfEditor* editor = frame->editor();
        QTRY_VERIFY_WITH_TIMEOUT(editor->hasHistogram(), kTimeoutMs);
        const int smallWidth = editor->width();
        // The numbers' row does not widen the side column (the measure tools' row does).
        // (the widest group without it, the layers', sets the column's width).
        QVERIFY(frame->parentWidget()->minimumSizeHint().width() <=
                t.w.layersPanel()->minimumSizeHint().width());
        saveIfAsked(frame, "tf_panel");
        const auto smallTicks = editor->valueTicks().size();
        QTest::mouseClick(frame->enlargeButton(), Qt::LeftButton);
        QVERIFY(frame->enlarged());
        QVERIFY(frame->dock() && frame->dock()->isVisible());
        QCOMPARE(frame->dock()->parentWidget(), static_cast<QWidget*>(&t.w));
        QTRY_VERIFY(editor->width() >= 800);
        QVERIFY(editor->width() > 2 * smallWidth);
        QVERIFY(editor->valueTicks().size() > smallTicks);
        QCOMPARE(editor->window(), static_cast<QWidget*>(frame->dock()));
        QTest::qWait(50);
        saveIfAsked(frame->dock(), "tf_enlarged");
        // A click on empty plot space adds a point there; the panel's curves follow.
        const auto before = t.w.appearancePanel()->appearance().scalarOpacity.points().size();
        const QRectF plot = editor->plotRect();
        click(editor, plot.topLeft() + QPointF(plot.width() * 0.37, plot.height() * 0.2));
        QCOMPARE(t.w.appearancePanel()->appearance().scalarOpacity.points().size(), before + 1);
        QVERIFY(t.w.appearancePanel()->appearanceEdited());
        QTest::mouseClick(frame->enlargeButton(), Qt::LeftButton);
        QVERIFY(!frame->enlarged());
        QVERIFY(!frame->dock()->isVisible());
        QCOMPARE(editor->window(), static_cast<QWidget*>(&t.w));
        QTRY_VERIFY(editor->width() < 600);
        // Again, then closed by the window's close button.
        QTest::mouseClick(frame->enlargeButton(), Qt::LeftButton);
        QVERIFY(frame->enlarged());
        frame->dock()->close();
        QTRY_VERIFY(!frame->enlarged());
        QCOMPARE(editor->window(), static_cast<QWidget*>(&t.w));
    }

    // Closing the viewer with the editor enlarged: nothing left dangling.
    void closeWhileEnlarged() {
        auto t = std::make_unique<Window>();
        TfEditorFrame* frame = t->w.appearancePanel()->tfEditorFrame();
        QTest::mouseClick(frame->enlargeButton(), Qt::LeftButton);
        QVERIFY(frame->enlarged());
        t->w.close();
        t.reset();
    }

    // A pressed point is selected; typed numbers move it exactly (Enter), clamped between its
    // neighbours and to 0..1; the 3D frame follows and the step undoes.
    void numericEntryOfTheSelectedPoint() {
        Window t;
        TfEditorFrame* frame = t.w.appearancePanel()->tfEditorFrame();
        TfEditor* editor = frame->editor();
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(t.w.renderView()), kTimeoutMs);
        const QImage before = t.w.renderView()->image();
        QVERIFY(!frame->valueSpin()->isEnabled());
        int i = 0;
        while (!editor->opacityPointVisible(i) || !editor->opacityPointVisible(i + 1) ||
               !editor->opacityPointVisible(i - 1))
            ++i;
        click(editor, editor->opacityPointPos(i));
        QCOMPARE(editor->selectedOpacityPoint(), i);
        QVERIFY(frame->valueSpin()->isEnabled());
        QVERIFY(frame->selectionLabel()->text().startsWith(QString("point %1 of").arg(i + 1)));
        const auto& pts = editor->opacity().points();
        const double lo = pts[std::size_t(i - 1)].x, hi = pts[std::size_t(i + 1)].x;
        const double target = std::round((lo + hi) / 2);
        typeInto(frame->valueSpin(), target);
        QCOMPARE(editor->opacity().points()[std::size_t(i)].x, target);
        typeInto(frame->opacitySpin(), 0.625);
        QCOMPARE(editor->opacity().points()[std::size_t(i)].y, 0.625);
        QCOMPARE(t.w.appearancePanel()->appearance().scalarOpacity.points()[std::size_t(i)].y,
                 0.625);
        // Past the right neighbour: stops just short of it (the order never changes).
        typeInto(frame->valueSpin(), hi + 1000);
        const double x = editor->opacity().points()[std::size_t(i)].x;
        QVERIFY(x < hi && x > hi - (editor->domainUpper() - editor->domainLower()) * 1e-3);
        QTRY_VERIFY_WITH_TIMEOUT(frameReady(t.w.renderView()), kTimeoutMs);
        QVERIFY(t.w.renderView()->image() != before);
        saveIfAsked(&t.w, "tf_numeric_window");
        // A colour stop: the value box edits it, the opacity box makes way for its colour.
        click(editor, editor->colorStopPos(1));
        QCOMPARE(editor->selectedColorStop(), 1);
        QVERIFY(frame->colorButton()->isVisibleTo(frame));
        QVERIFY(!frame->opacitySpin()->isVisibleTo(frame));
    }

    // The readout follows the cursor: value and opacity there, and the curve's opacity.
    void readoutUnderTheCursor() {
        Window t;
        TfEditor* editor = t.w.appearancePanel()->tfEditor();
        const QRectF plot = editor->plotRect();
        const QPointF at = plot.topLeft() + QPointF(plot.width() / 2, plot.height() * 0.75);
        sendMouse(editor, QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
        const double value =
            editor->domainLower() +
            (editor->domainUpper() - editor->domainLower()) * (at.x() - plot.left()) / plot.width();
        const QString text = editor->hoverText();
        QVERIFY2(text.startsWith(QString("value %1").arg(QString::number(value, 'g', 5))),
                 qPrintable(text));
        QVERIFY2(text.contains("opacity 0.25"), qPrintable(text));
        QVERIFY(
            text.contains(QString("curve %1").arg(editor->opacity().evaluate(value), 0, 'f', 2)));
        sendMouse(editor, QEvent::MouseMove, QPointF(-5, -5), Qt::NoButton, Qt::NoButton);
        QVERIFY(editor->hoverText().isEmpty());
    }
};

QTEST_MAIN(TfEditorTest)
#include "tf_editor_test.moc"
