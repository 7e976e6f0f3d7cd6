// SPDX-License-Identifier: BSD-3-Clause
#include "pqDeformArraySelectorWidget.h"

#include <pqCoreUtilities.h>
#include <vtkCommand.h>
#include <vtkSMArrayListDomain.h>
#include <vtkSMProperty.h>

#include <QComboBox>
#include <QHBoxLayout>
#include <QSignalBlocker>

pqDeformArraySelectorWidget::pqDeformArraySelectorWidget(
  vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent)
  : Superclass(proxy, parent)
  , ComboBox(new QComboBox(this))
  , Domain(property ? property->FindDomain<vtkSMArrayListDomain>() : nullptr)
{
  this->setProperty(property);
  this->setChangeAvailableAsChangeFinished(true);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->ComboBox->setObjectName("ComboBox");
  layout->addWidget(this->ComboBox);
  if (this->Domain)
  {
    pqCoreUtilities::connect(
      this->Domain, vtkCommand::DomainModifiedEvent, this, SLOT(updateItems()));
  }
  this->updateItems();
  QObject::connect(this->ComboBox, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
    &pqDeformArraySelectorWidget::arrayNameChanged);
  this->addPropertyLink(this, "arrayName", SIGNAL(arrayNameChanged()), property);
}

pqDeformArraySelectorWidget::~pqDeformArraySelectorWidget() = default;

QString pqDeformArraySelectorWidget::arrayName() const
{
  return this->ComboBox->currentText();
}

void pqDeformArraySelectorWidget::setArrayName(const QString& name)
{
  int index = this->ComboBox->findText(name);
  if (index < 0)
  {
    // A value outside the list (an array the input does not have yet) stays visible.
    const QSignalBlocker blocker(this->ComboBox);
    this->ComboBox->addItem(name);
    index = this->ComboBox->count() - 1;
  }
  this->ComboBox->setCurrentIndex(index);
}

void pqDeformArraySelectorWidget::updateItems()
{
  // The value does not change with the list: no signal, so Apply does not light up.
  const QString current = this->ComboBox->currentText();
  const QSignalBlocker blocker(this->ComboBox);
  this->ComboBox->clear();
  const unsigned int count = this->Domain ? this->Domain->GetNumberOfStrings() : 0;
  for (unsigned int i = 0; i < count; ++i)
  {
    this->ComboBox->addItem(QString::fromUtf8(this->Domain->GetString(i)));
  }
  if (!current.isEmpty())
  {
    this->setArrayName(current);
  }
}
