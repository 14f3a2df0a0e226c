// TfEditorFrame: the transfer-function editor with its numbers, as the appearance panel holds
// it. Under the editor: the selected handle's value and opacity (an opacity point) or value and
// colour (a colour stop), typed in and applied on Enter; and "Enlarge", which moves the editor
// with its numbers into a window of its own (a floating dock of the main window, which the user
// may dock at any side and resize; the panel shows a note meanwhile) and back ("Back to the
// panel", or closing that window). One editor either way: the curves are the panel's.
#pragma once

#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QWidget>

#include "tf_editor.h"

namespace lucent::viewer {

class TfEditorFrame : public QWidget {
public:
    explicit TfEditorFrame(QWidget* parent = nullptr);

    TfEditor* editor() const { return editor_; }
    QDoubleSpinBox* valueSpin() const { return value_; }
    QDoubleSpinBox* opacitySpin() const { return opacity_; }
    QPushButton* colorButton() const { return color_; }
    QPushButton* enlargeButton() const { return enlarge_; }
    // The selection as the numbers show it: "point 3 of 5", "colour stop 2 of 4", "-".
    QLabel* selectionLabel() const { return selection_; }

    void setEnlarged(bool enlarged);
    bool enlarged() const { return enlarged_; }
    // The window the enlarged editor is in (nullptr before the first Enlarge).
    QDockWidget* dock() const { return dock_; }
    static constexpr int kEnlargedWidth = 900;
    static constexpr int kEnlargedHeight = 420;

private:
    void showSelection();  // the numbers from the editor's selection
    void applyNumbers();

    QWidget* body_ = nullptr;  // the editor and its numbers: here or in dock_
    TfEditor* editor_ = nullptr;
    QLabel* selection_ = nullptr;
    QDoubleSpinBox* value_ = nullptr;
    QDoubleSpinBox* opacity_ = nullptr;
    QPushButton* color_ = nullptr;
    QPushButton* enlarge_ = nullptr;
    QLabel* away_ = nullptr;  // "in its own window" while enlarged
    QDockWidget* dock_ = nullptr;
    bool enlarged_ = false;
    bool showing_ = false;  // the numbers being set from the editor: no apply
};

}  // namespace lucent::viewer
