#!/usr/bin/python3
"""Reads a fem VTU back with VTK (the reader ParaView uses) and the HDF5 record with h5py; checks counts and arrays.

usage: check_fem_output.py VTU H5 CELLS DIM [REACTION_GROUP EXPECTED_FX REL_TOL]
The number of distinct material ids in the VTU must equal the number of /materials/names.
Exit 0 if every check passes, 1 with a message otherwise.
"""
import sys

import h5py
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def fail(msg):
    print("check_fem_output: " + msg)
    sys.exit(1)


def main():
    vtu, h5, cells, dim = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() < cells:
        fail(f"{vtu}: {grid.GetNumberOfCells()} VTK cells, expected at least {cells}")
    point_data = grid.GetPointData()
    u = point_data.GetArray("displacement")
    if u is None or u.GetNumberOfComponents() != 3 or u.GetNumberOfTuples() != grid.GetNumberOfPoints():
        fail(f"{vtu}: no 3-component displacement point array")
    # DataOut writes cell-wise data as point data of each cell's own patch (constant per cell).
    for name in ["material_id", "stress_xx", "stress_yy", "stress_xy"]:
        a = point_data.GetArray(name)
        if a is None or a.GetNumberOfTuples() != grid.GetNumberOfPoints():
            fail(f"{vtu}: array {name} missing or of wrong length")
        if not np.all(np.isfinite(vtk_to_numpy(a))):
            fail(f"{vtu}: {name} has non-finite values")
    materials = vtk_to_numpy(point_data.GetArray("material_id"))
    if materials.min() < 0 or materials.max() > 255:
        fail(f"{vtu}: material ids outside 0..255")
    with h5py.File(h5, "r") as f:
        if f["/mesh"].attrs["cells"] != cells:
            fail(f"{h5}: /mesh cells {f['/mesh'].attrs['cells']} != {cells}")
        if f["/mesh"].attrs["dim"] != dim:
            fail(f"{h5}: /mesh dim != {dim}")
        names = f["/materials/names"][()]
        present = np.unique(materials)
        if len(present) != len(names):
            fail(f"{vtu}: material ids {present} but {len(names)} materials in {h5}")
        groups = [g.decode() if isinstance(g, bytes) else g for g in f["/reactions/groups"][()]]
        force = f["/reactions/force"][()]
        if force.shape != (len(groups), 3):
            fail(f"{h5}: /reactions/force has shape {force.shape}")
        if len(sys.argv) > 5:
            g, fx, tol = sys.argv[5], float(sys.argv[6]), float(sys.argv[7])
            got = force[groups.index(g), 0]
            if abs(got - fx) > tol * abs(fx):
                fail(f"{h5}: reaction x on {g} is {got}, expected {fx} within {tol}")
        if "/series" in f:
            t = f["/series/time"][()]
            if len(t) < 2 or not np.all(np.diff(t) > 0):
                fail(f"{h5}: /series/time not increasing")
            for name in ["kinetic", "strain", "work"]:
                if f["/series/" + name].shape != t.shape:
                    fail(f"{h5}: /series/{name} shape")
    print(f"check_fem_output: {vtu}: {grid.GetNumberOfCells()} VTK cells, "
          f"{grid.GetNumberOfPoints()} points; {h5}: ok")


if __name__ == "__main__":
    main()
