"""Deform: space and skeletal deformation filters for VTK and ParaView.

    from deform import vtkGlobalDeformation
"""
# vtkmodules first, so that the wrapped base classes are registered.
import vtkmodules.vtkCommonExecutionModel  # noqa: F401

from .DeformFilters import *  # noqa: F401,F403
