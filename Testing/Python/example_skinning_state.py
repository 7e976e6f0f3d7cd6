"""pvpython (under xvfb-run): the skinning example states load and do what they say.
- Data/Examples/skinning_twisted_cylinder.py: the volumes of the closed cylinder under the
  90 degree twist (vtkMassProperties): dual-quaternion skinning changes it by less than
  0.1%, linear blend skinning loses between 10% and 18% (the candy wrapper: 14%); the twisted end turned by 90 degrees.
- Data/Examples/skinning_armadillo_points.py: each point handle's own mesh point lands on
  the posed handle (its weight is 1 there, to the weights' tolerance), unmoved handles'
  points stay, and the linear and dual-quaternion results agree (point handles only
  translate).
Posing again does not bind again.
Usage: pvpython example_skinning_state.py STATE_FILE   (the plugin autoloads from PV_PLUGIN_PATH)
"""
import builtins as B  # ParaView's Programmable Filter puts numpy_interface.algorithms
import math           # (sum, max, abs, volume, ...) into __main__, over the builtins
import runpy
import sys

from paraview import servermanager
import paraview.simple as simple
from vtkmodules.vtkFiltersCore import vtkMassProperties

import deform  # noqa: F401  (so that filter objects are the wrapped Deform classes)


def closed_volume(polydata):
    mass = vtkMassProperties()
    mass.SetInputData(polydata)
    mass.Update()
    return mass.GetVolume()


def fail(message):
    sys.exit("FAILED: " + message)


runpy.run_path(sys.argv[1])
if simple.FindSource("Dual quaternion") is not None:
    rest = servermanager.Fetch(simple.FindSource("Cylinder"))
    lbs_proxy, dqs_proxy = simple.FindSource("Linear blend"), simple.FindSource("Dual quaternion")
    lbs, dqs = servermanager.Fetch(lbs_proxy), servermanager.Fetch(dqs_proxy)
    v0, v_lbs, v_dqs = closed_volume(rest), closed_volume(lbs), closed_volume(dqs)
    loss_lbs, loss_dqs = 1 - v_lbs / v0, 1 - v_dqs / v0
    print("rest volume %.4f; LBS %.4f (loss %.2f%%), DQS %.4f (loss %.3f%%)"
          % (v0, v_lbs, 100 * loss_lbs, v_dqs, 100 * loss_dqs))
    if rest.GetNumberOfPoints() == 0 or B.any(
            out.GetNumberOfPoints() != rest.GetNumberOfPoints() for out in (lbs, dqs)):
        fail("the skinned cylinder lost points")
    if not B.abs(loss_dqs) < 0.001:  # this state's weights: measured 0.03% (README)
        fail("dual-quaternion skinning changed the volume by %.3f%%" % (100 * loss_dqs))
    if not 0.133 < loss_lbs < 0.143:  # this state's weights: measured 13.80% (README: 14%)
        fail("linear blend skinning lost %.3f%%, not the candy wrapper's 14%%" % (100 * loss_lbs))
    # The far end (z = 4) is turned by 90 degrees about z: its weights are the second bone's
    # alone (measured 2e-16 from the turn).
    worst = 0.0
    for i in range(rest.GetNumberOfPoints()):
        x, y = rest.GetPoint(i), dqs.GetPoint(i)
        if x[2] > 3.99:
            worst = B.max(worst, B.abs(y[0] + x[1]), B.abs(y[1] - x[0]), B.abs(y[2] - x[2]))
    print("far end vs a 90 degree turn: worst %.2e" % worst)
    if worst > 1e-9:
        fail("the twisted end is not turned by 90 degrees")
    binds = dqs_proxy.GetClientSideObject().GetBindCount()
    simple.FindSource("Pose").BoneRotations = [1, 0, 0, 1, 45]
    dqs = servermanager.Fetch(dqs_proxy)
    if dqs_proxy.GetClientSideObject().GetBindCount() != binds:
        fail("posing again bound the weights again")
    print("45 degrees: DQS loss %.3f%%" % (100 * (1 - closed_volume(dqs) / v0)))
else:
    skinned_proxy = simple.FindSource("Skinned armadillo")
    if skinned_proxy is None:
        fail("the state did not create its pipeline")
    rest_mesh = servermanager.Fetch(simple.FindSource("armadillo.vtp"))
    rest_handles = servermanager.Fetch(simple.FindSource("Handles"))
    posed_handles = servermanager.Fetch(simple.FindSource("Posed handles"))
    dqs = servermanager.Fetch(skinned_proxy)
    if dqs.GetNumberOfPoints() != rest_mesh.GetNumberOfPoints():
        fail("the skinned armadillo lost points")
    b = rest_mesh.GetBounds()
    mesh_size = math.sqrt(B.sum((b[2 * i + 1] - b[2 * i]) ** 2 for i in range(3)))
    worst = 0.0
    moved = 0
    for j in range(rest_handles.GetNumberOfPoints()):
        h, p = rest_handles.GetPoint(j), posed_handles.GetPoint(j)
        i = rest_mesh.FindPoint(h)
        y = dqs.GetPoint(i)
        worst = B.max(worst, B.max(B.abs(a - c) for a, c in zip(y, p)))
        moved += B.max(B.abs(a - c) for a, c in zip(h, p)) > 1e-3 * mesh_size
    print("%d handles (%d moved): worst handle error %.2e of the size" %
          (rest_handles.GetNumberOfPoints(), moved, worst / mesh_size))
    if moved != 2 or worst > 1e-7 * mesh_size:  # measured 1.1e-8 (float points)
        fail("the handles' own points do not follow the handles")
    skinned_proxy.Method = "Linear"
    lbs = servermanager.Fetch(skinned_proxy)
    difference = B.max(B.max(B.abs(a - c) for a, c in zip(lbs.GetPoint(i), dqs.GetPoint(i)))
                     for i in range(0, dqs.GetNumberOfPoints(), 7))
    print("LBS vs DQS (translations only): %.2e of the size" % (difference / mesh_size))
    if difference > 1e-9 * mesh_size:
        fail("linear and dual-quaternion skinning differ for translations")
print("1 passed, 0 failed")
