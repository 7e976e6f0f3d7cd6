// SPDX-License-Identifier: BSD-3-Clause
// A drop-down of the arrays of an optional input (panel_widget="deform_array_selector").
//
// ParaView 5.11's own array selector asks the domain for each entry's association, and an
// array list with a none_string on an input port that is still empty holds the none string
// without its association: "vtkSMArrayListDomain: Index out of range: 0", three times, each
// time the filter is created. This widget lists the domain's strings only (None and the arrays,
// in the domain's order) and keeps a value that is not (yet) in the list.
#ifndef pqDeformArraySelectorWidget_h
#define pqDeformArraySelectorWidget_h

#include <pqPropertyWidget.h>

class QComboBox;
class vtkSMArrayListDomain;

class pqDeformArraySelectorWidget : public pqPropertyWidget
{
  Q_OBJECT
  Q_PROPERTY(QString arrayName READ arrayName WRITE setArrayName NOTIFY arrayNameChanged)
  typedef pqPropertyWidget Superclass;

public:
  pqDeformArraySelectorWidget(
    vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent = nullptr);
  ~pqDeformArraySelectorWidget() override;

  QString arrayName() const;
  void setArrayName(const QString& name);

Q_SIGNALS:
  void arrayNameChanged();

private Q_SLOTS:
  void updateItems();

private:
  QComboBox* ComboBox;
  vtkSMArrayListDomain* Domain;
};

#endif
