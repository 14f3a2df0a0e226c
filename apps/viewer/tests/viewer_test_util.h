// Helpers the viewer's QTest suites share: a small head phantom, "a full frame is shown",
// synthetic mouse events, menu actions found by their text, and screenshots on request.
#pragma once

#include <lucent/volume/phantom.h>

#include <QApplication>
#include <QMenu>
#include <QMenuBar>
#include <QMouseEvent>
#include <cstdlib>
#include <memory>

#include "render_view.h"
#include "viewer_window.h"

namespace lucent::viewer::test {

inline constexpr int kTimeoutMs = 120000;  // the machine is slow and shared: generous

// The CT head phantom at 4 mm: small enough for quick frames, with anatomy in every view.
inline std::shared_ptr<const Volume> smallHeadPhantom(Vec3i dims = {48, 56, 48}) {
    HeadPhantomOptions o;
    o.dims = dims;
    o.spacingMm = {4, 4, 4};
    return std::make_shared<const Volume>(makeHeadPhantom(o).value());
}

inline bool frameReady(const RenderView* view) {
    return view->idle() && view->fullFramesShown() >= 1 && !view->image().isNull() &&
           view->image().size() == view->size();
}

inline void sendMouse(QWidget* w,
                      QEvent::Type type,
                      QPointF pos,
                      Qt::MouseButton button,
                      Qt::MouseButtons buttons,
                      Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, modifiers);
    QApplication::sendEvent(w, &e);
}

// The first action, in menu or submenu order, whose text (without '&') starts with `text`.
inline QAction* findAction(QMenu* menu, const QString& text) {
    for (QAction* a : menu->actions()) {
        if (a->text().remove('&').startsWith(text))
            return a;
        if (a->menu()) {
            if (QAction* inner = findAction(a->menu(), text))
                return inner;
        }
    }
    return nullptr;
}

inline QAction* menuAction(ViewerWindow& w, const QString& text) {
    for (QAction* top : w.menuBar()->actions()) {
        if (top->menu()) {
            if (QAction* a = findAction(top->menu(), text))
                return a;
        }
    }
    return nullptr;
}

// With LUCENT_VIEWER_SHOTS set, the widget as shown goes to that folder as a PNG (to look at).
inline void saveIfAsked(QWidget* what, const char* name) {
    if (const char* dir = std::getenv("LUCENT_VIEWER_SHOTS"); dir && *dir)
        what->grab().save(QString("%1/%2.png").arg(dir, name));
}

}  // namespace lucent::viewer::test
