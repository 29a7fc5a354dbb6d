# The crack network of a run in ParaView: opens RUN_DIR/snapshots/snapshots.pvd, checks it against the
# run's own records (summary.json, breaks.csv) and renders the final state's broken bonds,
# coloured by the temperature at which each broke, with the inclusions drawn.
#
#   xvfb-run -a -s "-screen 0 1280x1024x24 +extension GLX" pvbatch tools/paraview/crack_network.py RUN_DIR \
#       [--png FILE] [--check]
#
# (pvbatch from Debian's paraview + python3-paraview; xvfb-run only where there is no display.)
# --check: every snapshot of snapshots.pvd has the run's element and bond counts and its
# temperature as its time value; snapshots_by_iteration.pvd has every snapshot file, its
# iteration as time value; the final snapshot's broken bonds are the run's (summary.json) and
# the bonds of breaks.csv, each with the temperature breaks.csv gives it. Exit 1 naming the
# first mismatch; 2 for a run folder without snapshots.
import argparse
import csv
import json
import math
import os
import sys

from paraview import servermanager
from paraview.simple import (GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar, Glyph, Outline,
                             PVDReader, Render, SaveScreenshot, Show, Text, Threshold)
from vtkmodules.numpy_interface import dataset_adapter as dsa


def fail(message, code=1):
    print("crack_network: " + message, file=sys.stderr)
    sys.exit(code)


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    if a is None:
        fail("a snapshot has no field data %s" % name)
    return a.GetValue(0)


def snapshots(pvd):
    """(time value, data set) for every time step of a collection, as ParaView reads it."""
    reader = PVDReader(FileName=pvd)
    reader.UpdatePipelineInformation()
    out = []
    for t in reader.TimestepValues:
        reader.UpdatePipeline(t)
        out.append((t, servermanager.Fetch(reader)))
    return reader, out


def check(run_dir, summary, by_T, by_iteration):
    elements, bonds, broken = summary["elements"], summary["bonds"], summary["broken_bonds"]
    with open(os.path.join(run_dir, "breaks.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != broken:
        fail("breaks.csv has %d rows, summary.json %d broken bonds" % (len(rows), broken))
    # breaks.csv prints T with 6 significant digits: within 0.005 K below 1000 K.
    break_T = {int(r["bond"]): float(r["T [K]"]) for r in rows}
    times = [t for t, _ in by_T]
    if times != sorted(set(times)):
        fail("snapshots.pvd's time values are not increasing: %s" % times)
    for t, d in by_T:
        if d.GetNumberOfPoints() != elements or d.GetNumberOfCells() != bonds:
            fail("snapshot at t = %g: %d points, %d cells; the run has %d elements, %d bonds"
                 % (t, d.GetNumberOfPoints(), d.GetNumberOfCells(), elements, bonds))
        if t != field(d, "T_K"):
            fail("snapshot at time value %r has T_K = %r: the time value is not its temperature" % (t, field(d, "T_K")))
    files = [n for n in os.listdir(os.path.join(run_dir, "snapshots")) if n.endswith(".vtu")]
    if len(by_iteration) != len(files):
        fail("snapshots_by_iteration.pvd lists %d time steps, snapshots/ holds %d files" % (len(by_iteration), len(files)))
    for t, d in by_iteration:
        if t != field(d, "iteration"):
            fail("snapshots_by_iteration.pvd: time value %r, iteration %r" % (t, field(d, "iteration")))
    final = max((d for _, d in by_T), key=lambda d: field(d, "iteration"))
    if field(final, "iteration") != summary["iterations"]:
        fail("the latest snapshot of snapshots.pvd is at iteration %d, the run ended at %d"
             % (field(final, "iteration"), summary["iterations"]))
    cells = dsa.WrapDataObject(final).CellData
    flags, T = cells["broken"], cells["break_T_K"]
    found = {k for k in range(bonds) if flags[k]}
    if found != set(break_T):
        fail("the final snapshot's broken bonds (%d) are not breaks.csv's (%d)" % (len(found), len(break_T)))
    for k in found:
        if not abs(T[k] - break_T[k]) <= 0.005:
            fail("bond %d broke at %r K in the snapshot, %r K in breaks.csv" % (k, T[k], break_T[k]))
    intact_T = [T[k] for k in range(bonds) if not flags[k]]
    if not all(math.isnan(x) for x in intact_T):
        fail("an intact bond has a break temperature")
    per_element = dsa.WrapDataObject(final).PointData["broken_bonds"]
    if int(per_element.sum()) != 2 * broken:
        fail("the elements' broken_bonds add up to %d, not twice %d" % (int(per_element.sum()), broken))
    return final


def render(reader, final, final_time, summary, png):
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 900]
    view.Background = [1, 1, 1]
    try:  # ParaView >= 5.10 keeps the palette's background unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1
    view.ViewTime = final_time

    outline = Show(Outline(Input=reader), view)
    outline.DiffuseColor = outline.AmbientColor = [0.2, 0.2, 0.2]

    # The inclusions: a sphere of the element's radius for each inclusion element.
    spheres = Glyph(Input=reader, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius"]
    spheres.ScaleFactor = 2.0  # the sphere source has radius 0.5
    spheres.GlyphMode = "All Points"
    spheres.GlyphType.ThetaResolution = 12
    spheres.GlyphType.PhiResolution = 8
    inclusions = Threshold(Input=spheres, Scalars=["POINTS", "phase"], LowerThreshold=0.5, UpperThreshold=1.5)
    shown = Show(inclusions, view)
    shown.ColorArrayName = [None, ""]
    shown.DiffuseColor = shown.AmbientColor = [0.35, 0.55, 0.9]
    shown.Opacity = 0.25

    cracks = Threshold(Input=reader, Scalars=["CELLS", "broken"], LowerThreshold=0.5, UpperThreshold=1.5)
    lines = Show(cracks, view)
    lines.ColorArrayName = ["CELLS", "break_T_K"]
    lines.LineWidth = 3.0
    lines.RenderLinesAsTubes = 1
    lut = GetColorTransferFunction("break_T_K")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    cells = dsa.WrapDataObject(final).CellData
    T = [t for t, b in zip(cells["break_T_K"], cells["broken"]) if b]
    if T:
        lut.RescaleTransferFunction(min(T), max(T) if max(T) > min(T) else min(T) + 1.0)
    lines.LookupTable = lut
    lines.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "T at break [K]"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.RangeLabelFormat = "%.0f"
    bar.TitleFontSize = bar.LabelFontSize = 15
    bar.ScalarBarLength = 0.5

    text = Text(Text="%s at %.2f K: %d of %d bonds broken (damage %.3f), coloured by the temperature at which "
                     "each broke; inclusion elements in blue" % (summary["name"], field(final, "T_K"),
                                                                 summary["broken_bonds"], summary["bonds"],
                                                                 summary["damage"]))
    label = Show(text, view)
    label.Color = [0, 0, 0]
    label.FontSize = 15
    label.WindowLocation = "Upper Center"

    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(25)
    camera.Azimuth(35)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[1200, 900], CompressionLevel="9")
    print("crack_network: wrote %s" % png)


def main():
    p = argparse.ArgumentParser(description="check and render the crack network of a thermodem run in ParaView")
    p.add_argument("run_dir")
    p.add_argument("--png", help="the picture to write (default RUN_DIR/plots/crack_network.png)")
    p.add_argument("--check", action="store_true", help="check the snapshots against summary.json and breaks.csv")
    a = p.parse_args()
    pvd = os.path.join(a.run_dir, "snapshots", "snapshots.pvd")
    if not os.path.isfile(pvd):
        fail("%s: no snapshots/snapshots.pvd (run with output: {snapshots_every_iterations: N})" % a.run_dir, 2)
    with open(os.path.join(a.run_dir, "summary.json")) as f:
        summary = json.load(f)
    reader, by_T = snapshots(pvd)
    _, by_iteration = snapshots(os.path.join(a.run_dir, "snapshots", "snapshots_by_iteration.pvd"))
    final_time, final = max(by_T, key=lambda td: field(td[1], "iteration"))
    if a.check:
        check(a.run_dir, summary, by_T, by_iteration)
        print("crack_network: %d snapshots by temperature, %d by iteration; final state: %d elements, %d bonds, "
              "%d broken, as summary.json and breaks.csv" % (len(by_T), len(by_iteration), summary["elements"],
                                                            summary["bonds"], summary["broken_bonds"]))
    png = a.png or os.path.join(a.run_dir, "plots", "crack_network.png")
    os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
    render(reader, final, final_time, summary, png)


main()
