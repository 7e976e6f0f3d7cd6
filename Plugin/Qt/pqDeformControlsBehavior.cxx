// SPDX-License-Identifier: BSD-3-Clause
#include "pqDeformControlsBehavior.h"

#include <pqApplicationCore.h>
#include <pqDataRepresentation.h>
#include <pqPipelineSource.h>
#include <pqServerManagerModel.h>
#include <pqView.h>
#include <vtkDataObject.h>
#include <vtkNew.h>
#include <vtkPVXMLElement.h>
#include <vtkSMInputProperty.h>
#include <vtkSMParaViewPipelineControllerWithRendering.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMSourceProxy.h>
#include <vtkSMViewProxy.h>

#include <QPointer>
#include <QTimer>
#include <QVariant>

#include <cstring>
#include <set>
#include <utility>

namespace
{
// The property name of a Deform filter's hint that marks a GUI-created filter not yet applied.
const char* const PendingKey = "DeformControlsPending";

vtkPVXMLElement* ControlsHint(vtkSMProxy* proxy)
{
  vtkPVXMLElement* hints = proxy ? proxy->GetHints() : nullptr;
  return hints ? hints->FindNestedElementByName("DeformControls") : nullptr;
}

// Draws one representation in a control style: solid colour, no scalar colouring.
void ApplyStyle(vtkSMProxy* repr, const char* style)
{
  if (!repr || !style)
  {
    return;
  }
  vtkSMPropertyHelper(repr, "ColorArrayName", true)
    .SetInputArrayToProcess(vtkDataObject::FIELD_ASSOCIATION_POINTS, "");
  const double orange[3] = { 1.0, 0.55, 0.1 };
  const double blue[3] = { 0.25, 0.55, 1.0 };
  const double red[3] = { 0.9, 0.15, 0.15 };
  if (std::strcmp(style, "cage") == 0 || std::strcmp(style, "lattice") == 0)
  {
    const double* edge = std::strcmp(style, "cage") == 0 ? orange : blue;
    vtkSMPropertyHelper(repr, "Representation", true).Set("Surface With Edges");
    vtkSMPropertyHelper(repr, "Opacity", true).Set(0.25);
    vtkSMPropertyHelper(repr, "EdgeColor", true).Set(edge, 3);
    vtkSMPropertyHelper(repr, "DiffuseColor", true).Set(edge, 3);
    vtkSMPropertyHelper(repr, "AmbientColor", true).Set(edge, 3);
    vtkSMPropertyHelper(repr, "LineWidth", true).Set(2.0);
  }
  else if (std::strcmp(style, "curve") == 0)
  {
    // Bones and wires as tubes; point handles (vertex cells) of the same port as spheres.
    vtkSMPropertyHelper(repr, "Representation", true).Set("Wireframe");
    vtkSMPropertyHelper(repr, "LineWidth", true).Set(5.0);
    vtkSMPropertyHelper(repr, "RenderLinesAsTubes", true).Set(1);
    vtkSMPropertyHelper(repr, "PointSize", true).Set(12.0);
    vtkSMPropertyHelper(repr, "RenderPointsAsSpheres", true).Set(1);
    vtkSMPropertyHelper(repr, "DiffuseColor", true).Set(red, 3);
    vtkSMPropertyHelper(repr, "AmbientColor", true).Set(red, 3);
  }
  else if (std::strcmp(style, "points") == 0)
  {
    vtkSMPropertyHelper(repr, "Representation", true).Set("Points");
    vtkSMPropertyHelper(repr, "PointSize", true).Set(12.0);
    vtkSMPropertyHelper(repr, "RenderPointsAsSpheres", true).Set(1);
    vtkSMPropertyHelper(repr, "DiffuseColor", true).Set(red, 3);
    vtkSMPropertyHelper(repr, "AmbientColor", true).Set(red, 3);
  }
  repr->UpdateVTKObjects();
}

// Calls `visit(producer, port)` for every connection of an input property.
template <typename Visit>
void ForEachInput(vtkSMProxy* proxy, const char* property, Visit visit)
{
  auto* input = property && *property
    ? vtkSMInputProperty::SafeDownCast(proxy->GetProperty(property))
    : nullptr;
  if (!input)
  {
    return;
  }
  for (unsigned int i = 0; i < input->GetNumberOfProxies(); ++i)
  {
    if (auto* producer = vtkSMSourceProxy::SafeDownCast(input->GetProxy(i)))
    {
      visit(producer, static_cast<int>(input->GetOutputPortForConnection(i)));
    }
  }
}

bool HasInput(vtkSMProxy* proxy, const char* property)
{
  bool any = false;
  ForEachInput(proxy, property, [&](vtkSMSourceProxy*, int) { any = true; });
  return any;
}

// The first-Apply work for one view: what the hint asks, in its order.
void ShowControls(pqPipelineSource* source, pqView* view)
{
  vtkSMProxy* proxy = source->getProxy();
  vtkPVXMLElement* hint = ControlsHint(proxy);
  auto* viewProxy = vtkSMViewProxy::SafeDownCast(view ? view->getProxy() : nullptr);
  if (!hint || !viewProxy)
  {
    return;
  }
  vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
  // What HideInput hid stays hidden: a control fed by the mesh's own producer (centres
  // taken from the mesh) must not show the mesh again.
  std::set<std::pair<vtkSMSourceProxy*, int>> hidden;
  for (unsigned int i = 0; i < hint->GetNumberOfNestedElements(); ++i)
  {
    vtkPVXMLElement* item = hint->GetNestedElement(i);
    const char* name = item->GetName();
    if (std::strcmp(name, "HideInput") == 0)
    {
      ForEachInput(proxy, item->GetAttribute("property"),
        [&](vtkSMSourceProxy* producer, int port)
        {
          controller->Hide(producer, port, viewProxy);
          hidden.insert({ producer, port });
        });
    }
    else if (std::strcmp(name, "Control") == 0)
    {
      const char* moved = item->GetAttribute("property");
      const char* rest = item->GetAttribute("rest");
      const char* style = item->GetAttribute("style");
      const bool useMoved = HasInput(proxy, moved);
      if (useMoved)
      {
        ForEachInput(proxy, rest,
          [&](vtkSMSourceProxy* producer, int port)
          { controller->Hide(producer, port, viewProxy); });
      }
      ForEachInput(proxy, useMoved ? moved : rest,
        [&](vtkSMSourceProxy* producer, int port)
        {
          if (hidden.count({ producer, port }) == 0)
          {
            ApplyStyle(controller->Show(producer, port, viewProxy), style);
          }
        });
    }
    else if (std::strcmp(name, "Output") == 0)
    {
      for (pqDataRepresentation* repr : source->getRepresentations(0, view))
      {
        ApplyStyle(repr->getProxy(), item->GetAttribute("style"));
      }
    }
  }
  view->render();
}
}

pqDeformControlsBehavior::pqDeformControlsBehavior(QObject* parent)
  : QObject(parent)
{
}

pqDeformControlsBehavior::~pqDeformControlsBehavior() = default;

void pqDeformControlsBehavior::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(
    model, &pqServerManagerModel::sourceAdded, this, &pqDeformControlsBehavior::onSourceAdded);
}

void pqDeformControlsBehavior::shutdown() {}

void pqDeformControlsBehavior::onSourceAdded(pqPipelineSource* source)
{
  if (source && ControlsHint(source->getProxy()))
  {
    QObject::connect(source, &pqProxy::modifiedStateChanged, this,
      &pqDeformControlsBehavior::onModifiedStateChanged);
  }
}

void pqDeformControlsBehavior::onModifiedStateChanged(pqServerManagerModelItem* item)
{
  auto* source = qobject_cast<pqPipelineSource*>(item);
  if (!source)
  {
    return;
  }
  // The GUI marks a filter it creates UNINITIALIZED; Apply makes it UNMODIFIED. A filter
  // made by a script or a state never passes through UNINITIALIZED.
  if (source->modifiedState() == pqProxy::UNINITIALIZED)
  {
    source->setProperty(PendingKey, true);
    return;
  }
  if (!source->property(PendingKey).toBool() || source->modifiedState() != pqProxy::UNMODIFIED)
  {
    return;
  }
  source->setProperty(PendingKey, false);
  // After Apply has finished showing the output (and hiding inputs as the hint says).
  QPointer<pqPipelineSource> guarded(source);
  QTimer::singleShot(0, this,
    [guarded]()
    {
      if (guarded)
      {
        for (pqView* view : guarded->getViews())
        {
          ShowControls(guarded, view);
        }
      }
    });
}
