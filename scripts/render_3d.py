"""pvbatch script: 3-D pictures of a pmfrag run's fracture from its XDMF sidecar.

    pvbatch render_3d.py RUN.xmf OUT_PREFIX [TIME ...]

For each time (default: every frame) two PNGs: OUT_PREFIX_<frame>_fracture.png, the
particles with damage >= 0.25 (a quarter of their bonds broken: the crack faces) coloured by
damage inside the outline of the whole specimen; and OUT_PREFIX_<frame>_clip.png, the half
of the specimen beyond its mid x-plane, every particle coloured by damage (the inside of the
cracks, e.g. the X-shaped crack of the compressed block). Each picture has a title (the
case name, what is shown, the time in microseconds and the frame) and a labelled colour bar
(damage [-], the fraction of a particle's bonds broken, 0 to 1), drawn in black on the white
background. Run it through scripts/pictures_3d.py, which provides the display.
"""
import os
import sys

from paraview.simple import (Clip, ColorBy, GetActiveViewOrCreate,
                             GetAnimationScene, GetColorTransferFunction, GetScalarBar, Outline,
                             Render, ResetCamera, SaveScreenshot, Show, Text, Threshold,
                             Xdmf3ReaderT)

xmf, prefix = os.path.abspath(sys.argv[1]), sys.argv[2]
reader = Xdmf3ReaderT(FileName=[xmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues) if hasattr(reader.TimestepValues, "__len__") else [0.0]
wanted = [float(t) for t in sys.argv[3:]] or times

# Both blocks of a frame (particles as vertices, bonds as lines) share the points and their
# damage array; drawn as points, the two give the same picture, so the reader is used whole.
particles = reader

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1000, 800]
view.OrientationAxesVisibility = 1
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
lut = GetColorTransferFunction("damage")
lut.ApplyPreset("Inferno (matplotlib)", True)
lut.InvertTransferFunction()
lut.RescaleTransferFunction(0.0, 1.0)
# ParaView's default bar is white text for a dark background: invisible on white
bar = GetScalarBar(lut, view)
bar.Title = "damage [-]: fraction of bonds broken"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
bar.TitleFontSize, bar.LabelFontSize = 18, 16
bar.TitleBold = 1
bar.ScalarBarLength = 0.45
bar.RangeLabelFormat = "%-#.2f"
bar.AutomaticLabelFormat = 0
bar.LabelFormat = "%-#.2f"
name = os.path.splitext(os.path.basename(xmf))[0]  # the case's [run] name
title = Text()
title_display = None


def show_title(text):
    """The title in black at the top centre of the picture."""
    global title_display
    title.Text = text
    title_display = Show(title, view)
    title_display.Color = [0.0, 0.0, 0.0]
    title_display.FontSize = 22
    title_display.WindowLocation = "Upper Center"
    title_display.Visibility = 1


def show_points(source, size):
    d = Show(source, view)
    d.SetRepresentationType("Points")
    d.PointSize = size
    ColorBy(d, ("POINTS", "damage"))
    d.LookupTable = lut
    lut.AutomaticRescaleRangeMode = "Never"  # damage is 0..1 in every picture
    lut.RescaleTransferFunction(0.0, 1.0)
    d.SetScalarBarVisibility(view, True)
    return d


def camera():
    cam = view.GetActiveCamera()
    cam.SetFocalPoint(0, 0, 0)
    cam.SetPosition(1.0, 0.6, 1.4)
    cam.SetViewUp(0, 1, 0)
    ResetCamera(view)


scene = GetAnimationScene()
for k, t in enumerate(wanted):
    frame = min(range(len(times)), key=lambda i: abs(times[i] - t))
    scene.AnimationTime = times[frame]
    view.ViewTime = times[frame]
    for r in list(view.Representations):
        r.Visibility = 0
    outline = Show(Outline(Input=particles), view)
    outline.AmbientColor = outline.DiffuseColor = [0.3, 0.3, 0.3]
    cracks = Threshold(Input=particles)
    cracks.Scalars = ["POINTS", "damage"]
    cracks.LowerThreshold = 0.25
    cracks.UpperThreshold = 1.0
    cracks.ThresholdMethod = "Between"
    show_points(cracks, 4)
    when = "t = %.4g \u00b5s (frame %d)" % (times[frame] * 1e6, frame)
    show_title("%s: crack faces (damage >= 0.25), %s" % (name, when))
    camera()
    Render(view)
    SaveScreenshot("%s_%06d_fracture.png" % (prefix, frame), view, ImageResolution=[1000, 800])
    print("  title: %s" % title.Text)
    for r in list(view.Representations):
        r.Visibility = 0
    info = particles.GetDataInformation().GetBounds()
    clip = Clip(Input=particles)
    clip.ClipType = "Plane"
    clip.ClipType.Origin = [0.5 * (info[0] + info[1]), 0.5 * (info[2] + info[3]),
                            0.5 * (info[4] + info[5])]
    clip.ClipType.Normal = [-1.0, 0.0, 0.0]
    try:
        clip.Crinkleclip = 1  # whole cells (vertices) only
    except AttributeError:
        pass
    show_points(clip, 3)
    show_title("%s: half beyond the mid x-plane, %s" % (name, when))
    camera()
    Render(view)
    SaveScreenshot("%s_%06d_clip.png" % (prefix, frame), view, ImageResolution=[1000, 800])
    print("  title: %s" % title.Text)
    print("frame %d (t = %g s): %s_%06d_{fracture,clip}.png" % (frame, times[frame], prefix, frame))
