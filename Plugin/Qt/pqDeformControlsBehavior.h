// SPDX-License-Identifier: BSD-3-Clause
// Deform's ParaView GUI behaviour: after a Deform filter's first Apply, keep its control
// objects visible and drawn so that they can be seen and manipulated.
//
// ParaView's own Apply hides every input of a filter (the Visibility hint's replace_input
// applies to all input ports at once), so a cage, a lattice or a skeleton vanished with the
// mesh. The filters set replace_input="0" and describe their ports in a <DeformControls>
// hint instead; on the first Apply this behaviour, for each view the filter is shown in:
//  - hides the inputs named by <HideInput property="..."/> (the mesh being deformed);
//  - shows the producer of <Control property="..." rest="..." style="..."/> (or of `rest`
//    when `property` is empty), hides `rest` when both are set, and styles it;
//  - styles the filter's own output with <Output style="..."/> (builders' lattices and cages).
// Styles: "cage" (translucent surface with edges), "lattice" (translucent surface with
// edges), "curve" (thick lines as tubes), "points" (large spheres). Scripts and loaded
// states are left as they are: only a filter created in the GUI and applied is touched.
#ifndef pqDeformControlsBehavior_h
#define pqDeformControlsBehavior_h

#include <QObject>

class pqPipelineSource;
class pqServerManagerModelItem;

class pqDeformControlsBehavior : public QObject
{
  Q_OBJECT

public:
  explicit pqDeformControlsBehavior(QObject* parent = nullptr);
  ~pqDeformControlsBehavior() override;

  void startup();
  void shutdown();

private Q_SLOTS:
  void onSourceAdded(pqPipelineSource* source);
  void onModifiedStateChanged(pqServerManagerModelItem* item);
};

#endif
