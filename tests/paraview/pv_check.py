# Runs inside ParaView's own Python (pvbatch or pvpython, under xvfb-run on a machine
# without a display): opens a run's .xmf with the XDMF3 reader ParaView proposes for it and
# checks what a user would see against the expectations that test_paraview.py computed
# from the HDF5 file with h5py.
#
#   pvbatch pv_check.py EXPECTED.json RUN.xmf OUT.png
#
# Exit status 0 when every check passes; prints one line per failure otherwise.
import json
import os
import sys

from paraview.simple import (GetActiveViewOrCreate, OpenDataFile, Render, ResetCamera,
                             SaveScreenshot, Show, Threshold, XDMFReader,
                             Xdmf3ReaderT)
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

import numpy as np

expected_path, xmf_path, png_path = sys.argv[1:4]
# Absolute: ParaView 5.11's Xdmf3 readers resolve the HDF5 references of a bare relative
# name ("run.xmf") against "run.xmf" itself and fail to open "run.xmfrun.h5".
xmf_path = os.path.abspath(xmf_path)
with open(expected_path) as f:
    exp = json.load(f)

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL: " + message, flush=True)


VTK_VERTEX, VTK_POLY_VERTEX, VTK_LINE, VTK_POLY_LINE = 1, 2, 3, 4


def leaves(data):
    """The leaf datasets of a composite dataset (or the dataset itself), in order."""
    if data is None:
        return []
    if data.IsA("vtkMultiBlockDataSet"):
        return [leaf for b in range(data.GetNumberOfBlocks()) for leaf in leaves(data.GetBlock(b))]
    if data.IsA("vtkPartitionedDataSet"):  # vtkMultiPieceDataSet: Xdmf3ReaderS's spatial grids
        return [leaf for b in range(data.GetNumberOfPartitions())
                for leaf in leaves(data.GetPartition(b))]
    return [data]


def blocks_by_kind(data):
    """{"particles": the vertex-cell grid, "bonds": the line-cell grid} of one frame. The
    readers differ in naming (Xdmf3ReaderT and XDMFReader keep the grid names, Xdmf3ReaderS
    returns unnamed pieces), so the grids are told apart by their cells."""
    out = {}
    for leaf in leaves(data):
        types = cell_types(leaf)
        if types and types <= {VTK_VERTEX, VTK_POLY_VERTEX}:
            out.setdefault("particles", leaf)
        elif types and types <= {VTK_LINE, VTK_POLY_LINE}:
            out.setdefault("bonds", leaf)
        else:
            out.setdefault("other", leaf)
    return out


def cell_types(ds):
    return {ds.GetCellType(c) for c in range(ds.GetNumberOfCells())}


def cell_sizes(ds):
    return {ds.GetCell(c).GetNumberOfPoints() for c in range(ds.GetNumberOfCells())}


n, dim = exp["particle_count"], exp["dim"]

def output_at(proxy, t):
    """The proxy's output data at time t (pvbatch runs the pipeline in this process)."""
    proxy.UpdatePipeline(t)
    return proxy.GetClientSideObject().GetOutputDataObject(0)


def check_reader(reader, label, vector_components):
    """Counts, arrays, time steps and a Threshold on damage, frame by frame."""
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    check(len(times) == len(exp["times"]),
          label + ": %d time steps, expected %d" % (len(times), len(exp["times"])))
    for t, e in zip(times, exp["times"]):
        check(abs(t - e) <= 1e-12 * max(1.0, abs(e)), label + ": time step %r, expected %r" % (t, e))

    threshold = Threshold(Input=reader)
    threshold.Scalars = ["POINTS", "damage"]
    threshold.LowerThreshold = 1e-9  # the smallest non-zero damage is 1/14 (BCC)
    threshold.UpperThreshold = 2.0
    threshold.ThresholdMethod = "Between"

    for k, t in enumerate(exp["times"]):
        blocks = blocks_by_kind(output_at(reader, t))
        check(set(blocks) >= {"particles", "bonds"} or exp["intact_bonds"][k] == 0,
              label + ": frame %d: blocks %s, expected particles and bonds" % (k, sorted(blocks)))
        p = blocks.get("particles")
        if p is None:
            check(False, label + ": frame %d: no particles block" % k)
            continue
        check(p.GetNumberOfPoints() == n, label + ": frame %d: %d points, expected %d"
              % (k, p.GetNumberOfPoints(), n))
        check(p.GetNumberOfCells() == n, label + ": frame %d: %d particle cells, expected %d"
              % (k, p.GetNumberOfCells(), n))
        check(cell_types(p) <= {VTK_VERTEX, VTK_POLY_VERTEX} and cell_sizes(p) == {1},
              label + ": frame %d: particle cells are not single vertices (types %s)" % (k, cell_types(p)))
        bounds = p.GetBounds()
        for d in range(dim):
            lo, hi = exp["bounds"][k][d]
            check(abs(bounds[2 * d] - lo) <= 1e-12 and abs(bounds[2 * d + 1] - hi) <= 1e-12,
                  label + ": frame %d: bounds %s, expected %s" % (k, bounds, exp["bounds"][k]))
        pd = p.GetPointData()
        for name, components in (("velocity", vector_components), ("force", vector_components), ("damage", 1), ("phase", 1)):
            a = pd.GetArray(name)
            check(a is not None, label + ": frame %d: no point array %s" % (k, name))
            if a is not None:
                check(a.GetNumberOfTuples() == n and a.GetNumberOfComponents() == components,
                      label + ": frame %d: %s is %d x %d, expected %d x %d" % (
                          k, name, a.GetNumberOfTuples(), a.GetNumberOfComponents(), n, components))
        damage = pd.GetArray("damage")
        if damage is not None:
            damaged = int(np.count_nonzero(vtk_to_numpy(damage) > 0))
            check(damaged == exp["damaged"][k], label + ": frame %d: %d damaged particles in ParaView, h5py "
                  "says %d" % (k, damaged, exp["damaged"][k]))
        b = blocks.get("bonds")
        if exp["intact_bonds"][k] > 0 and b is not None:
            check(b.GetNumberOfCells() == exp["intact_bonds"][k],
                  label + ": frame %d: %d bond cells, expected %d intact bonds"
                  % (k, b.GetNumberOfCells(), exp["intact_bonds"][k]))
            check(cell_types(b) <= {VTK_LINE, VTK_POLY_LINE} and cell_sizes(b) == {2},
                  label + ": frame %d: bond cells are not 2-point lines (types %s)" % (k, cell_types(b)))
            check(b.GetNumberOfPoints() == n, label + ": frame %d: bonds grid has %d points"
                  % (k, b.GetNumberOfPoints()))

        # Threshold on damage > 0 selects exactly the damaged particles (as vertex cells).
        selected = blocks_by_kind(output_at(threshold, t)).get("particles")
        got = 0 if selected is None else selected.GetNumberOfCells()
        got_points = 0 if selected is None else selected.GetNumberOfPoints()
        check(got == exp["damaged"][k] and got_points == exp["damaged"][k],
              label + ": frame %d: Threshold damage > 0 gives %d cells / %d points, h5py counts %d damaged "
              "particles" % (k, got, got_points, exp["damaged"][k]))
        if selected is not None and got > 0:
            d = vtk_to_numpy(selected.GetPointData().GetArray("damage"))
            check(bool(np.all(d > 0)), label + ": frame %d: Threshold kept an undamaged particle" % k)


# The reader ParaView picks for .xmf (OpenDataFile, like the GUI's default choice).
reader = OpenDataFile(xmf_path)
reader_name = reader.GetXMLName()
print("default reader: " + reader_name, flush=True)
check(reader_name.startswith("Xdmf3Reader"), "default reader is %s, not an Xdmf3 reader"
      % reader_name)
check_reader(reader, reader_name, dim)
# The other two XDMF readers a user may pick from the same list read the same cells (the
# XDMF 2 reader pads 2-D vectors to three components).
check_reader(Xdmf3ReaderT(FileName=[xmf_path]), "Xdmf3ReaderT", dim)
check_reader(XDMFReader(FileNames=[xmf_path]), "XDMFReader", 3)

check(exp["damaged"][-1] > 0, "the run has no damaged particle (the case must crack)")

# The default view: Show with default representation and colouring, camera reset, render.
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 600]
view.ViewTime = exp["times"][-1]
display = Show(reader, view)
print("default view: %s representation, coloured by %s"
      % (display.Representation, list(display.ColorArrayName)), flush=True)
ResetCamera(view)
bounds_ok = view.GetActiveCamera().GetParallelScale() > 0
check(bounds_ok, "camera reset found no bounds")
Render(view)
SaveScreenshot(png_path, view, ImageResolution=[800, 600])

png = vtkPNGReader()
png.SetFileName(png_path)
png.Update()
image = png.GetOutput()
w, h, _ = image.GetDimensions()
pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
background = pixels[0, 0].astype(int)
differs = np.any(np.abs(pixels.astype(int) - background) > 8, axis=2)
fraction = float(differs.mean())
variance = float(pixels.astype(float).var())
print("png %s: %dx%d, %.1f %% non-background pixels, variance %.1f"
      % (png_path, w, h, 100 * fraction, variance), flush=True)
check(fraction > 0.02, "rendered image is blank: %.2f %% non-background pixels" % (100 * fraction))
check(variance > 1.0, "rendered image has no contrast (variance %.2f)" % variance)

print("%s: %d checks failed" % (xmf_path, len(failures)) if failures else "%s: all checks passed"
      % xmf_path, flush=True)
# os._exit, not sys.exit: Debian's ParaView 5.11 under Xvfb aborts in its X teardown
# (GLXBadContext in X_GLXMakeCurrent) after everything is done, which would mask the result.
sys.stdout.flush()
sys.stderr.flush()
os._exit(1 if failures else 0)
