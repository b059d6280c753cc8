"""Opens every kind of output of a caisson run with VTK's own readers (ParaView's build of VTK,
Debian's python3-paraview, run with /usr/bin/python3) and checks them against the HDF5 files
(h5py) and against docs/output.md:

- particles.xdmf with the three XDMF readers ParaView offers ("Xdmf3 Reader T", "Xdmf3 Reader S",
  "XDMF Reader"): every output time, every block (the phases and the caisson's outline, FE: its
  mesh) with cells, the block names (XDMF Reader; Xdmf3 Reader T keeps the blocks in the index's
  order without names, S merges them into the pieces of one block by design), every array
  docs/output.md documents for the block (and no HDF5 dataset it does not), and one value of
  each array equal to the HDF5 dataset's;
- FE: structure.pvd (vtkPVDReader) and each structure-NNNNN.vtu (vtkXMLUnstructuredGridReader):
  one VTU per particle output time, cells, every documented array, the points in the world
  frame (the same as the HDF5 copy of the mesh, and the deformed blade tip on the outline's);
- the outline: closed, its lowest vertex the blade tip of structure.csv at the last output.

usage: check_outputs.py RUN_DIR DOCS_OUTPUT_MD [--fe]
"""
import math
import os
import re
import sys
import xml.etree.ElementTree as ET

try:
    import h5py
    from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from paraview.modules.vtkPVVTKExtensionsIOCore import vtkPVDReader
except ImportError as e:
    print("FAIL: %s: the output check needs h5py and ParaView's VTK (Debian python3-h5py and "
          "python3-paraview; scripts/install-dependencies.sh)" % e)
    sys.exit(1)
import numpy as np

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what)
    return ok


def documented_fields(doc_path):
    """block -> set of field names, from the rows '| block | `field`, `field` | ... |' of the
    field tables of docs/output.md."""
    fields = {}
    for line in open(doc_path):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or not re.fullmatch(r"[a-z_]+", cells[0]):
            continue
        names = re.findall(r"`([a-z_0-9]+)`", cells[1])
        if names:
            fields.setdefault(cells[0], set()).update(names)
    return fields


def blocks_of(data):
    """name -> dataset of a vtkMultiBlockDataSet (the readers' output for one time)."""
    out = {}
    for i in range(data.GetNumberOfBlocks()):
        meta = data.GetMetaData(i) if data.HasMetaData(i) else None
        name = meta.Get(vtkCompositeDataSet.NAME()) if meta else None
        out[name] = data.GetBlock(i)
    return out


def leaves(data):
    """Every dataset below a composite dataset (pieces or blocks)."""
    if data is None:
        return []
    if data.IsA("vtkDataSet"):
        return [data]
    if data.IsA("vtkMultiPieceDataSet"):
        return [p for i in range(data.GetNumberOfPieces()) for p in leaves(data.GetPiece(i))]
    return [p for i in range(data.GetNumberOfBlocks()) for p in leaves(data.GetBlock(i))]


def array_of(ds, name):
    for data in (ds.GetPointData(), ds.GetCellData()):
        a = data.GetArray(name)
        if a is not None:
            return vtk_to_numpy(a)
    return None


def close(a, b, rel=1e-12, abs_=0.0):
    a, b = np.asarray(a, dtype=float).ravel(), np.asarray(b, dtype=float).ravel()
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= abs_ + rel * np.abs(b)))


def check_block(where, name, ds, group, documented):
    """One block of one time: cells, documented arrays, one value of each against the HDF5."""
    n = int(group.attrs["count"])
    check(ds.GetNumberOfPoints() == n, "%s %s: %d points, HDF5 count %d"
          % (where, name, ds.GetNumberOfPoints(), n))
    check(ds.GetNumberOfCells() > 0, "%s %s: no cells" % (where, name))
    for field in sorted(group.keys()) if documented else ():
        check(field in documented.get(name, ()), "%s %s: HDF5 dataset '%s' is not in "
              "docs/output.md" % (where, name, field))
    for field in sorted(documented.get(name, ())):
        if not check(field in group, "%s %s: documented field '%s' not in the HDF5 group"
                     % (where, name, field)):
            continue
        h5 = group[field][()]
        k = len(h5) // 2  # one value: the middle row
        if field == "position":
            p = vtk_to_numpy(ds.GetPoints().GetData())[k]
            check(close(p[:h5.shape[1]], h5[k]), "%s %s: point %d %s, HDF5 %s"
                  % (where, name, k, p, h5[k]))
        elif field == "connectivity":
            cell = ds.GetCell(k)
            ids = [cell.GetPointId(j) for j in range(cell.GetNumberOfPoints())]
            check(close(ids, h5[k]), "%s %s: cell %d points %s, HDF5 %s"
                  % (where, name, k, ids, h5[k]))
        else:
            a = array_of(ds, field)
            if check(a is not None, "%s %s: documented array '%s' not read" % (where, name, field)):
                check(close(a[k], h5[k]), "%s %s: %s[%d] = %s, HDF5 %s"
                      % (where, name, field, k, a[k], h5[k]))


run, doc = sys.argv[1], sys.argv[2]
fe = "--fe" in sys.argv[3:]
documented = documented_fields(doc)
for block in ("water", "soil", "walls", "caisson") + (("caisson_fe",) if fe else ()):
    check(block in documented, "docs/output.md documents no field of block '%s'" % block)

# ---- particles.xdmf --------------------------------------------------------------------------
xdmf = os.path.join(run, "particles.xdmf")
index = ET.parse(xdmf).getroot()
# the index: a spatial collection of temporal collections, one per block, named by it
collections = [g for g in index.iter("Grid") if g.get("CollectionType") == "Temporal"]
block_order = [c.get("Name") for c in collections]
by_time = {}  # time -> (HDF5 file, names of the blocks that have a grid at that time)
for c in collections:
    for grid in c.findall("Grid"):
        check(grid.get("Name") == c.get("Name"), "the collection '%s' holds a grid '%s'"
              % (c.get("Name"), grid.get("Name")))
        t = float(grid.find("Time").get("Value"))
        item = grid.find(".//DataItem").text.strip()
        entry = by_time.setdefault(t, (os.path.join(run, item.split(":")[0]), []))
        check(entry[0] == os.path.join(run, item.split(":")[0]),
              "t = %g: two HDF5 files %s, %s" % (t, entry[0], item))
        entry[1].append(c.get("Name"))
steps = [(t, by_time[t][0], by_time[t][1]) for t in sorted(by_time)]
check(len(steps) >= 2, "particles.xdmf has %d output times (at least the first and the last)"
      % len(steps))

readers = {}
for kind in ("Xdmf3ReaderT", "Xdmf3ReaderS", "XDMFReader"):
    r = vtkXdmfReader() if kind == "XDMFReader" else vtkXdmf3Reader()
    if kind != "XDMFReader":
        r.SetFileSeriesAsTime(kind == "Xdmf3ReaderT")
    r.SetFileName(xdmf)
    r.UpdateInformation()
    times = r.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    check(times is not None and close(times, [s[0] for s in steps]),
          "%s: times %s, the index's %s" % (kind, times, [s[0] for s in steps]))
    readers[kind] = r

last_outline = None
for t, h5_path, names in steps:
    expected = ["water", "soil", "walls", "caisson"] + (["caisson_fe"] if fe else [])
    check(all(b in names for b in expected), "t = %g: blocks %s, expected %s" % (t, names, expected))
    with h5py.File(h5_path, "r") as f:
        check(abs(f.attrs["time"] - t) <= 1e-12 * max(1.0, abs(t)), "t = %g: the HDF5 file's time %g"
              % (t, f.attrs["time"]))
        for kind, r in readers.items():
            r.UpdateTimeStep(t)
            data = r.GetOutputDataObject(0)
            where = "%s t = %g" % (kind, t)
            if kind == "Xdmf3ReaderS":
                # by design one multi-piece dataset (its files are spatial partitions): no names
                pieces = leaves(data)
                check(len(pieces) == len(names), "%s: %d pieces, %d grids" % (where, len(pieces),
                                                                              len(names)))
                for name, ds in zip(names, pieces):
                    check_block(where, name, ds, f[name], {})
                continue
            if kind == "Xdmf3ReaderT":
                # one block per temporal collection, in the index's order (this reader names the
                # blocks of grids, not of collections)
                blocks = dict(zip(names, [data.GetBlock(i) for i in range(data.GetNumberOfBlocks())]))
                check(data.GetNumberOfBlocks() == len(names), "%s: %d blocks, %d grids"
                      % (where, data.GetNumberOfBlocks(), len(names)))
            else:
                blocks = blocks_of(data)
                check(sorted(n for n in blocks if n) == sorted(names), "%s: blocks %s, grids %s"
                      % (where, sorted(n for n in blocks if n), sorted(names)))
            for name in names:
                if check(name in blocks and blocks[name] is not None,
                         "%s: no block '%s'" % (where, name)):
                    check_block(where, name, blocks[name], f[name], documented)
        # the outline is closed (the top joins the open contact surface's ends)
        outline = f["caisson"]
        check(outline["connectivity"].shape[0] == int(outline.attrs["count"]),
              "t = %g: the outline has %d segments for %d vertices (closed: as many)"
              % (t, outline["connectivity"].shape[0], int(outline.attrs["count"])))
        last_outline = (t, outline["position"][()])
        if fe:
            fe_points = f["caisson_fe"]["position"][()]
            fe_vm = f["caisson_fe"]["von_mises"][()]

# the blade tip of the last output is the tip of structure.csv (written at the end)
rows = [l.strip().split(",") for l in open(os.path.join(run, "structure.csv"))]
col = dict((name, i) for i, name in enumerate(rows[0]))
t_end, tip_y = float(rows[-1][col["time"]]), float(rows[-1][col["tip_position_y"]])
if last_outline is not None:
    check(abs(last_outline[0] - t_end) <= 1e-9 * max(1.0, t_end),
          "the last output (t = %g) is not at the end (t = %g)" % (last_outline[0], t_end))
    lowest = last_outline[1][:, 1].min()
    # rigid: the tip exactly; FE: the tip moved by the wall's deformation (well below 0.1 m)
    check(abs(lowest - tip_y) <= (0.1 if fe else 1e-9 * abs(tip_y)),
          "the outline's lowest vertex y = %.9g, structure.csv's tip %.9g" % (lowest, tip_y))

# ---- the FE wall: structure.pvd and its VTUs ---------------------------------------------------
if fe:
    pvd_path = os.path.join(run, "structure.pvd")
    records = [(float(d.get("timestep")), d.get("file"))
               for d in ET.parse(pvd_path).getroot().iter("DataSet")]
    check(close([r[0] for r in records], [s[0] for s in steps], rel=1e-9),
          "structure.pvd times %s, the particle output times %s"
          % ([r[0] for r in records], [s[0] for s in steps]))
    pvd = vtkPVDReader()
    pvd.SetFileName(pvd_path)
    pvd.UpdateInformation()
    pvd_times = pvd.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    check(pvd_times is not None and close(pvd_times, [r[0] for r in records], rel=1e-9),
          "vtkPVDReader: times %s, records %s" % (pvd_times, [r[0] for r in records]))
    pvd.UpdateTimeStep(records[-1][0])
    check(pvd.GetOutputDataObject(0).GetNumberOfCells() > 0, "vtkPVDReader: no cells at the end")
    for t, name in records:
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(os.path.join(run, name))
        r.Update()
        ds = r.GetOutput()
        check(ds.GetNumberOfCells() > 0, "%s: no cells" % name)
        # the VTU has the fields of the mesh block caisson_fe
        for field in sorted(documented.get("caisson_fe", set()) - {"position", "connectivity"}):
            check(array_of(ds, field) is not None, "%s: documented array '%s' missing"
                  % (name, field))
    # the last VTU is the HDF5 copy of the mesh of the last output (float32 in the VTU)
    points = vtk_to_numpy(ds.GetPoints().GetData())[:, :2]
    check(points.shape == fe_points.shape and close(points, fe_points, rel=1e-6, abs_=1e-5),
          "the last VTU's points differ from the HDF5 caisson_fe/position")
    vm = array_of(ds, "von_mises")
    check(vm is not None and close(vm, fe_vm, rel=1e-5, abs_=1e-3 * float(np.max(fe_vm))),
          "the last VTU's von_mises differs from the HDF5 caisson_fe/von_mises")
    # world frame: the mesh's lowest point, moved by its displacement, is the outline's tip
    u = array_of(ds, "displacement")
    k = int(np.argmin(points[:, 1]))
    tip = points[k] + u[k, :2]
    outline = last_outline[1]
    nearest = outline[np.argmin(np.hypot(outline[:, 0] - tip[0], outline[:, 1] - tip[1]))]
    check(float(np.hypot(*(tip - nearest))) < 1e-4,
          "the VTU's deformed blade tip %s is not on the outline (nearest vertex %s)"
          % (tip, nearest))
    check(abs(points[k, 1] - tip_y) < 1e-4, "the VTU's blade tip y = %.6g, structure.csv's %.6g"
          % (points[k, 1], tip_y))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("outputs of %s: %d output times, %d blocks each, read by Xdmf3ReaderT, Xdmf3ReaderS, "
      "XDMFReader%s: all checks passed" % (run, len(steps), len(steps[-1][2]),
                                          ", vtkPVDReader, vtkXMLUnstructuredGridReader" if fe
                                          else ""))
