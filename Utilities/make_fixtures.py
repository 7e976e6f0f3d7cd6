"""Writes the purpose-made fixtures in Data/ (run with /usr/bin/python3 from the repo root).

Data/beam.vtu: a 1 x 1 x 10 hexahedral beam along z (4 x 4 x 40 cells), with a point
scalar "Temperature", a point vector "Velocity" (active vectors) and a cell scalar
"MaterialId": a stand-in for a finite-element mesh.
"""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

image = vtkImageData()
image.SetDimensions(5, 5, 41)
image.SetSpacing(0.25, 0.25, 0.25)
image.SetOrigin(-0.5, -0.5, -5.0)
grid_filter = vtkAppendFilter()
grid_filter.AddInputData(image)
grid_filter.Update()
beam = grid_filter.GetOutput()

xyz = np.array([beam.GetPoint(i) for i in range(beam.GetNumberOfPoints())])
temperature = numpy_to_vtk(20.0 + 5.0 * xyz[:, 2], deep=True)
temperature.SetName("Temperature")
velocity = numpy_to_vtk(np.column_stack((np.zeros(len(xyz)), 0.1 * xyz[:, 2], np.ones(len(xyz)))), deep=True)
velocity.SetName("Velocity")
material = numpy_to_vtk((np.arange(beam.GetNumberOfCells()) // 16 % 4).astype(np.int32), deep=True)
material.SetName("MaterialId")
beam.GetPointData().AddArray(temperature)
beam.GetPointData().SetVectors(velocity)
beam.GetCellData().AddArray(material)

writer = vtkXMLUnstructuredGridWriter()
writer.SetFileName("Data/beam.vtu")
writer.SetInputData(beam)
writer.SetDataModeToAppended()
writer.SetCompressorTypeToZLib()
writer.Write()
print("wrote Data/beam.vtu:", beam.GetNumberOfPoints(), "points,", beam.GetNumberOfCells(), "cells")
