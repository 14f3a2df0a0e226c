#include "tf_editor_frame.h"

#include <QHBoxLayout>
#include <QMainWindow>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace lucent::viewer {

namespace {
void setSwatch(QPushButton* b, const QColor& c) {
    b->setStyleSheet(QString("background-color: %1;").arg(c.name()));
}
}  // namespace

TfEditorFrame::TfEditorFrame(QWidget* parent) : QWidget(parent) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(0, 0, 0, 0);
    body_ = new QWidget(this);
    auto* column = new QVBoxLayout(body_);
    column->setContentsMargins(0, 0, 0, 0);
    editor_ = new TfEditor(body_);
    editor_->setMinimumHeight(150);
    column->addWidget(editor_, 1);
    auto* row = new QHBoxLayout();
    row->setContentsMargins(0, 0, 0, 0);
    selection_ = new QLabel("-", body_);
    selection_->setMinimumWidth(40);
    value_ = new QDoubleSpinBox(body_);
    opacity_ = new QDoubleSpinBox(body_);
    value_->setToolTip("the selected point's value (Enter applies)");
    opacity_->setToolTip("the selected point's opacity, 0..1 (Enter applies)");
    opacity_->setRange(0, 1);
    opacity_->setDecimals(3);
    opacity_->setSingleStep(0.05);
    for (auto* spin : {value_, opacity_}) {
        spin->setKeyboardTracking(false);
        spin->setEnabled(false);
    }
    color_ = new QPushButton(body_);
    color_->setFixedWidth(28);
    color_->setToolTip("the selected colour stop's colour");
    color_->hide();
    enlarge_ = new QPushButton("Enlarge", body_);
    enlarge_->setToolTip("the editor in a window of its own (dockable, resizable)");
    // Two rows, so that the side column stays as narrow as it was.
    auto* top = new QHBoxLayout();
    top->setContentsMargins(0, 0, 0, 0);
    top->addWidget(selection_, 1);
    top->addWidget(enlarge_);
    row->addWidget(value_, 1);
    row->addWidget(opacity_, 1);
    row->addWidget(color_);
    column->addLayout(top);
    column->addLayout(row);
    outer->addWidget(body_);
    away_ = new QLabel("The editor is in its own window.", this);
    away_->setStyleSheet("color: gray;");
    away_->hide();
    outer->addWidget(away_);

    editor_->onSelectionChanged = [this] { showSelection(); };
    QObject::connect(value_, &QDoubleSpinBox::valueChanged, this, [this] { applyNumbers(); });
    QObject::connect(opacity_, &QDoubleSpinBox::valueChanged, this, [this] { applyNumbers(); });
    QObject::connect(color_, &QPushButton::clicked, this, [this] {
        const int s = editor_->selectedColorStop();
        if (s < 0 || !editor_->pickColor)
            return;
        const auto& rgb = editor_->color().points()[std::size_t(s)].rgb;
        const QColor initial = QColor::fromRgbF(float(rgb[0]), float(rgb[1]), float(rgb[2]));
        if (auto c = editor_->pickColor(initial))
            editor_->setColorStop(s, editor_->color().points()[std::size_t(s)].x, *c);
    });
    QObject::connect(enlarge_, &QPushButton::clicked, this, [this] { setEnlarged(!enlarged_); });
}

void TfEditorFrame::showSelection() {
    showing_ = true;
    const QSignalBlocker bv(value_), bo(opacity_);
    // The value's decimals and step follow the axis (HU: whole numbers, 0..1 data: 4 places).
    const double span = editor_->domainUpper() - editor_->domainLower();
    const int decimals = span >= 100 ? 0 : span >= 1 ? 2 : 4;
    value_->setDecimals(decimals);
    // Handles are inside the axis' domain (points outside it are not selectable).
    value_->setRange(editor_->domainLower(), editor_->domainUpper());
    value_->setSingleStep(std::max(std::pow(10.0, -decimals), span / 200));
    const int p = editor_->selectedOpacityPoint();
    const int s = editor_->selectedColorStop();
    if (p >= 0) {
        const auto& pt = editor_->opacity().points()[std::size_t(p)];
        selection_->setText(
            QString("point %1 of %2").arg(p + 1).arg(editor_->opacity().points().size()));
        value_->setValue(pt.x);
        opacity_->setValue(pt.y);
    } else if (s >= 0) {
        const auto& st = editor_->color().points()[std::size_t(s)];
        selection_->setText(
            QString("stop %1 of %2").arg(s + 1).arg(editor_->color().points().size()));
        value_->setValue(st.x);
        setSwatch(color_, QColor::fromRgbF(float(std::clamp(st.rgb[0], 0.0, 1.0)),
                                           float(std::clamp(st.rgb[1], 0.0, 1.0)),
                                           float(std::clamp(st.rgb[2], 0.0, 1.0))));
    } else {
        selection_->setText("-");
    }
    value_->setEnabled(p >= 0 || s >= 0);
    opacity_->setEnabled(p >= 0);
    opacity_->setVisible(s < 0);
    color_->setVisible(s >= 0);
    showing_ = false;
}

void TfEditorFrame::applyNumbers() {
    if (showing_)
        return;
    if (const int p = editor_->selectedOpacityPoint(); p >= 0)
        editor_->setOpacityPoint(p, value_->value(), opacity_->value());
    else if (const int s = editor_->selectedColorStop(); s >= 0)
        editor_->setColorStop(s, value_->value());
}

void TfEditorFrame::setEnlarged(bool enlarged) {
    if (enlarged == enlarged_)
        return;
    enlarged_ = enlarged;
    if (enlarged) {
        if (!dock_) {
            dock_ = new QDockWidget("Transfer function", window());
            dock_->setObjectName("transferFunctionDock");
            dock_->setAllowedAreas(Qt::AllDockWidgetAreas);
            // Closing the window brings the editor back to the panel.
            QObject::connect(dock_, &QDockWidget::visibilityChanged, this, [this](bool visible) {
                if (!visible && enlarged_ && dock_ && !dock_->isVisible())
                    setEnlarged(false);
            });
            QObject::connect(dock_, &QObject::destroyed, this, [this] {
                dock_ = nullptr;  // the window is going, with the editor if it is in there
                if (body_ && !isAncestorOf(body_))
                    body_ = nullptr;
                enlarged_ = false;
            });
        }
        if (auto* main = qobject_cast<QMainWindow*>(window()); main && main != dock_->parent()) {
            dock_->setParent(main);
        }
        if (auto* main = qobject_cast<QMainWindow*>(dock_->parentWidget()))
            main->addDockWidget(Qt::BottomDockWidgetArea, dock_);
        dock_->setWidget(body_);
        dock_->setFloating(true);
        dock_->resize(kEnlargedWidth, kEnlargedHeight);
        dock_->show();
        body_->show();
        away_->show();
        enlarge_->setText("Back to the panel");
    } else {
        if (!dock_ || !body_)
            return;
        dock_->setWidget(nullptr);
        body_->setParent(this);
        layout()->removeWidget(away_);
        static_cast<QVBoxLayout*>(layout())->insertWidget(0, body_);
        static_cast<QVBoxLayout*>(layout())->addWidget(away_);
        body_->show();
        away_->hide();
        dock_->hide();
        enlarge_->setText("Enlarge");
    }
}

}  // namespace lucent::viewer
