// MeasurementTable: the side column's Measure group. Tool buttons (crosshair, ruler, angle,
// rectangle, ellipse: what the left button does in the slice views), the table of the
// measurements with their values (a row picked highlights its measurement and moves the
// slices to it), Delete, Clear and Export (CSV or JSON). It holds no measurements itself:
// the window gives the list with setItems and acts on the callbacks.
#pragma once

#include <QAbstractButton>
#include <QGroupBox>
#include <QPushButton>
#include <QTableWidget>
#include <functional>
#include <map>
#include <vector>

#include "measurements.h"

namespace lucent::viewer {

class MeasurementTable : public QGroupBox {
public:
    explicit MeasurementTable(QWidget* parent = nullptr);

    void setItems(const std::vector<MeasuredItem>& items);
    void setTool(MeasureTool tool);  // checks its button (no callback)
    QAbstractButton* toolButton(MeasureTool tool) const { return tools_.at(tool); }
    QTableWidget* table() const { return table_; }
    QPushButton* deleteButton() const { return delete_; }
    QPushButton* exportButton() const { return export_; }
    int selectedRow() const;

    std::function<void(MeasureTool)> onTool;
    std::function<void(int row)> onSelected;  // -1: none
    std::function<void(int row)> onDelete;
    std::function<void()> onClear;
    std::function<void()> onExport;

private:
    std::map<MeasureTool, QAbstractButton*> tools_;
    QTableWidget* table_ = nullptr;
    QPushButton* delete_ = nullptr;
    QPushButton* clear_ = nullptr;
    QPushButton* export_ = nullptr;
};

}  // namespace lucent::viewer
