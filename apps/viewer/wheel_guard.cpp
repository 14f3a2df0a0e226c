#include "wheel_guard.h"

#include <QAbstractScrollArea>
#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QEvent>
#include <QScrollBar>

namespace lucent::viewer {

namespace {

class WheelFilter : public QObject {
public:
    using QObject::QObject;

protected:
    bool eventFilter(QObject* watched, QEvent* event) override {
        if (event->type() != QEvent::Wheel)
            return false;
        const auto* w = static_cast<QWidget*>(watched);
        if (w->hasFocus())
            return false;
        // To the enclosing scroll area's scroll bar, as the area itself forwards wheel events
        // (QApplication would not propagate a wheel event that was not spontaneous).
        for (QWidget* p = w->parentWidget(); p; p = p->parentWidget()) {
            if (auto* area = qobject_cast<QAbstractScrollArea*>(p)) {
                QCoreApplication::sendEvent(area->verticalScrollBar(), event);
                return true;
            }
        }
        event->ignore();  // no scroll area: the parents may take it
        return true;
    }
};

}  // namespace

void guardWheel(QWidget* root) {
    auto* filter = new WheelFilter(root);
    const auto guard = [filter](QWidget* w) {
        w->setFocusPolicy(Qt::StrongFocus);
        w->installEventFilter(filter);
    };
    for (auto* w : root->findChildren<QAbstractSlider*>()) {
        if (!qobject_cast<QScrollBar*>(w))
            guard(w);  // scroll bars (a combo box's list) scroll
    }
    for (auto* w : root->findChildren<QComboBox*>()) guard(w);
    for (auto* w : root->findChildren<QAbstractSpinBox*>()) guard(w);
}

}  // namespace lucent::viewer
