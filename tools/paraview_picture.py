#!/usr/bin/env pvpython
"""The last flow-field slice of a run with its membrane, rendered by ParaView (docs/img/paraview_demo.png).

Usage: xvfb-run -a pvpython tools/paraview_picture.py RUN.xdmf [-o PNG] [--field NAME]

Opens RUN.xdmf with ParaView's default reader for it (OpenDataFile), takes the last time, colours
the cells by NAME (default velocity_x: the shear flow), draws the velocity of every other cell as
an arrow and the membrane (with a vesicle) as a closed black line. Needs a display: xvfb-run gives
it one (Debian's ParaView renders through X only). The demo picture comes from

    mpirun -n 2 build/mpcves run input/vesicle_demo.ini --set run.fields_every=2000 -o demo.h5
    xvfb-run -a pvpython tools/paraview_picture.py demo.xdmf -o docs/img/paraview_demo.png
"""
import argparse
import os

from paraview.simple import (Calculator, CellCenters, ColorBy, CreateView, ExtractCellsByType,
                             Glyph, GetColorTransferFunction, GetScalarBar, OpenDataFile, Render,
                             SaveScreenshot, Show, UpdatePipeline)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("xdmf", help="RUN.xdmf written next to RUN.fields.h5")
    ap.add_argument("-o", "--output", default="paraview_demo.png", help="the PNG to write")
    ap.add_argument("--field", default="velocity_x", help="the cell array that colours the field")
    a = ap.parse_args()

    reader = OpenDataFile(os.path.abspath(a.xdmf))  # the Xdmf3 readers need the full path
    if reader is None:
        raise SystemExit("paraview_picture.py: ParaView has no reader for %s" % a.xdmf)
    reader.UpdatePipelineInformation()
    t = reader.TimestepValues
    t = t[-1] if hasattr(t, "__len__") and len(t) else 0.0
    UpdatePipeline(time=t, proxy=reader)
    data = reader.GetDataInformation()
    bounds = data.GetBounds()
    lx, ly = bounds[1] - bounds[0], bounds[3] - bounds[2]

    view = CreateView("RenderView")
    view.ViewSize = [1400, int(1400 * ly / lx) + 140]
    view.ViewTime = t
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    view.UseColorPaletteForBackground = 0

    # the cells (quadrilaterals) and the ring (one polygon), by cell type: Xdmf3ReaderS hands the
    # two grids of a time over as unnamed pieces of one block
    cells = ExtractCellsByType(Input=reader, CellTypes=["Quadrilateral"])
    shown = Show(cells, view)
    ColorBy(shown, ("CELLS", a.field))
    lut = GetColorTransferFunction(a.field)
    lut.ApplyPreset("Cool to Warm", True)
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "%s  [a/tau]" % a.field if a.field.startswith("velocity") else a.field
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Any Location"
    bar.Position = [0.3, 0.01]
    bar.ScalarBarLength = 0.4

    # the mean velocity as arrows at the cell centres
    vel = Calculator(Input=cells, AttributeType="Cell Data", ResultArrayName="velocity",
                     Function="velocity_x*iHat + velocity_y*jHat")
    centres = CellCenters(Input=vel)
    arrows = Glyph(Input=centres, GlyphType="2D Glyph", OrientationArray=["POINTS", "velocity"],
                   ScaleArray=["POINTS", "velocity"], ScaleFactor=4.0,
                   GlyphMode="Every Nth Point", Stride=2)
    arrows.GlyphType.GlyphType = "Arrow"
    a_shown = Show(arrows, view)
    a_shown.ColorArrayName = [None, ""]
    a_shown.AmbientColor = a_shown.DiffuseColor = [0.1, 0.1, 0.1]

    ring = ExtractCellsByType(Input=reader, CellTypes=["Polygon"])
    UpdatePipeline(time=t, proxy=ring)
    if ring.GetDataInformation().GetNumberOfCells():
        r_shown = Show(ring, view)
        r_shown.ColorArrayName = [None, ""]
        r_shown.SetRepresentationType("Wireframe")
        r_shown.AmbientColor = r_shown.DiffuseColor = [0, 0, 0]
        r_shown.LineWidth = 4.0

    Render(view)  # the first render resets the camera: place it after
    # the channel across the width, the colour bar in the strip below it
    w, h = view.ViewSize
    half = 0.5 * 1.03 * lx * h / w  # half the view's height in cells
    fy = ly + 0.015 * lx - half
    view.CameraPosition = [lx / 2, fy, 10 * lx]
    view.CameraFocalPoint = [lx / 2, fy, 0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = half
    Render(view)
    SaveScreenshot(a.output, view, ImageResolution=view.ViewSize)
    print("wrote %s (t = %g, %s)" % (a.output, t, reader.GetXMLName()))


if __name__ == "__main__":
    main()
