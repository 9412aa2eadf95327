#!/usr/bin/env bash
# The output files through the readers users open them with (issue 14): pyh5md, the H5MD reference
# library (PyPI, in the virtual environment tools/setup makes), and ParaView's three XDMF readers
# (pvpython: Xdmf3ReaderS, Xdmf3ReaderT and the legacy XDMFReader). Runs a short vesicle scene on
# 2 ranks and a solvent scene on 1, both with flow fields, then
#  * pyh5md opens OUTPUT.h5 and OUTPUT.fields.h5 and reads every element; the H5MD 1.1 points the
#    issue found broken are checked: the units module and the syntax of every unit, a unit on every
#    time, particles_group an object reference, one HDF5 type per key across runs, auto keys as
#    given, integer observables as integers, the fields file's h5md group and observables_file;
#  * each XDMF reader, in a pvpython of its own, opens OUTPUT.xdmf without a message: one time per
#    slice, every field with cells_x * cells_y values equal to the file's cell by cell (X = x,
#    Y = y, z = 0), the membrane a closed polygon of N_p points in that plane, inside the field's
#    bounds, the ring's points those of OUTPUT.h5 at that step, around the inner fluid;
#  * tools/paraview_picture.py renders the vesicle run's last slice (under xvfb-run).
# Exits 77 (ctest's SKIP_RETURN_CODE) with a message when a reader is missing, after checking with
# the ones present. MPCVES_PYH5MD_PYTHON and MPCVES_PVPYTHON name other interpreters.
# Usage: readers.sh MPCVES MPIEXEC
set -u
if [ $# -ne 2 ]; then
    echo "usage: $0 MPCVES MPIEXEC" >&2
    exit 2
fi
mpcves=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") mpiexec=$2
here=$(cd "$(dirname "$0")" && pwd)
input=$here/../input
pyh5md_py=${MPCVES_PYH5MD_PYTHON-/opt/mpcves-venv/bin/python}
pvpython=${MPCVES_PVPYTHON-$(command -v pvpython || true)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export HDF5_USE_FILE_LOCKING=FALSE
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
passes=0 fails=0 skipped=""
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL $1"; [ -n "${2:-}" ] && [ -f "$2" ] && sed 's/^/    /' "$2" | tail -40; fails=$((fails + 1)); }

have_pyh5md=0 have_pv=0
if [ -x "$pyh5md_py" ] && "$pyh5md_py" -c 'import pyh5md, h5py, numpy' > /dev/null 2>&1; then
    have_pyh5md=1
else
    skipped="$skipped pyh5md (no $pyh5md_py with pyh5md, h5py and numpy: tools/setup makes it);"
fi
if [ -n "$pvpython" ] && [ -x "$pvpython" ] && "$pvpython" -c 'import paraview.simple, h5py, numpy' > /dev/null 2>&1; then
    have_pv=1
else
    skipped="$skipped ParaView's XDMF readers (no pvpython with h5py and numpy: apt-get install paraview);"
fi
if [ $have_pyh5md -eq 0 ] && [ $have_pv -eq 0 ]; then
    echo "skipped:$skipped"
    exit 77
fi

# run NAME RANKS ARGS...: a simulation that must exit 0 and leave NAME.h5, NAME.fields.h5, NAME.xdmf.
run() {
    local name=$1 ranks=$2
    shift 2
    if timeout 180 "$mpiexec" -n "$ranks" "$mpcves" run "$@" -o "$work/$name.h5" --quiet > "$name.run.txt" 2>&1 \
        && [ -s "$name.h5" ] && [ -s "$name.fields.h5" ] && [ -s "$name.xdmf" ]; then
        pass
    else
        fail "simulation $name (rc $?)" "$name.run.txt"
    fi
}
run ves 2 "$input/vesicle_demo.ini" --set run.steps=3000 --set run.fields_every=1000
run sol 1 "$input/demo.ini" --set run.steps=1000 --set run.fields_every=500
# the same keys given where the others are auto: their types must not change
run given 1 "$input/vesicle_demo.ini" --set run.steps=400 --set run.fields_every=400 \
    --set vesicle.x0=14 --set vesicle.y0=8.5 --set vesicle.eta_out=24 --set walls.enabled=true

if [ $have_pyh5md -eq 1 ]; then
    cat > h5md_check.py <<'PY'
import re, sys
import h5py, numpy as np, pyh5md

SYMBOLS = {"a", "m_out", "tau", "rad"}
FACTOR = re.compile(r"^([A-Za-z_]+)([+-][1-9][0-9]*)?$")
problems = []

def bad(msg):
    problems.append(msg)

def check_unit(obj):
    if "unit" not in obj.attrs:
        return
    a = obj.attrs.get_id("unit")
    t = a.get_type()
    if not (t.get_class() == h5py.h5t.STRING and t.is_variable_str()):
        bad("%s: unit is not a variable-length string" % obj.name)
    u = obj.attrs["unit"]
    u = u.decode() if isinstance(u, bytes) else u
    seen = set()
    for i, f in enumerate(u.split(" ")):
        if i == 0 and re.match(r"^[0-9]+(\.[0-9]+)?$", f):
            continue
        m = FACTOR.match(f)
        if not m or m.group(1) not in SYMBOLS or m.group(1) in seen:
            bad("%s: unit %r is not in the units module's syntax over %s" % (obj.name, u, sorted(SYMBOLS)))
            return
        seen.add(m.group(1))

def header(f, path):
    g = f["h5md"]
    if list(g.attrs["version"]) != [1, 1]:
        bad("%s: h5md version %s" % (path, g.attrs["version"]))
    for grp, keys in (("author", ["name"]), ("creator", ["name", "version"])):
        for k in keys:
            if k not in g[grp].attrs:
                bad("%s: h5md/%s lacks %s" % (path, grp, k))
    u = g.get("modules/units")
    if u is None or list(u.attrs.get("version", [])) != [1, 0] or "system" not in u.attrs:
        bad("%s: no h5md/modules/units with version [1, 0] and system" % path)

def read_all(path):
    """Every H5MD element through pyh5md: a group with step and value is time-dependent, any other
    dataset fixed. Returns the elements read."""
    f = pyh5md.File(path, "r")
    header(f, path)
    n = 0
    def visit(g):
        nonlocal n
        for name, obj in g.items():
            if isinstance(obj, h5py.Group):
                if "step" in obj and "value" in obj:
                    e = pyh5md.element(g, name)
                    if e.element_type != "TimeElement":
                        bad("%s: %s" % (obj.name, e.element_type))
                    v, s, t = e.value[()], e.step[()], e.time[()]
                    if not (len(v) == len(s) == len(t) > 0):
                        bad("%s: value, step, time of %d, %d, %d rows" % (obj.name, len(v), len(s), len(t)))
                    if "unit" not in e.time.attrs:
                        bad("%s/time has no unit" % obj.name)
                    check_unit(e.value)
                    check_unit(e.time)
                    n += 1
                else:
                    visit(obj)
            else:
                e = pyh5md.element(g, name)
                if e.element_type != "FixedElement":
                    bad("%s: %s" % (obj.name, e.element_type))
                e.value[()]
                check_unit(obj)
                n += 1
    visit(f)
    return f, n

runs = {}
for name in sys.argv[1:]:
    try:
        f, n = read_all(name + ".h5")
        ff, nf = read_all(name + ".fields.h5")
    except Exception as e:  # pyh5md refuses a file by an assertion
        bad("%s: pyh5md cannot read the files: %s %s" % (name, type(e).__name__, e))
        continue
    runs[name] = f
    print("%s.h5: %d elements read; %s.fields.h5: %d" % (name, n, name, nf))
    if ff.attrs.get("observables_file") not in (name + ".h5", (name + ".h5").encode()):
        bad("%s.fields.h5: observables_file = %r" % (name, ff.attrs.get("observables_file")))
    for k in ff["fields"]:
        if k != "step" and "unit" not in ff["fields/" + k].attrs:
            bad("%s.fields.h5: fields/%s has no unit" % (name, k))
    for k in ("particles", "leaks"):
        if "observables/" + k in f and f["observables/%s/value" % k].dtype.kind != "i":
            bad("%s.h5: observables/%s is %s" % (name, k, f["observables/%s/value" % k].dtype))
    for k, v in f["parameters"].items():
        if isinstance(v, h5py.Group):
            for key, val in v.attrs.items():
                if isinstance(val, bytes) and val in (b"true", b"false"):
                    bad("%s.h5: parameters/%s %s is the string %r" % (name, k, key, val))
    if "connectivity/membrane" in f:
        ref = f["connectivity/membrane"].attrs["particles_group"]
        if not isinstance(ref, h5py.Reference) or f[ref].name != "/particles/membrane":
            bad("%s.h5: particles_group is %r, not a reference to /particles/membrane" % (name, ref))

# One HDF5 type per key in every run; auto keys as given, their values under derived.
kinds = {}
for name, f in runs.items():
    for sec, g in f["parameters"].items():
        if isinstance(g, h5py.Group) and sec != "derived":
            for key in g.attrs:
                a = g.attrs.get_id(key).get_type().get_class()
                kinds.setdefault((sec, key), {})[name] = a
for key, by_run in kinds.items():
    if len(set(by_run.values())) > 1:
        bad("parameters/%s %s has HDF5 classes %s in different runs" % (key[0], key[1], by_run))
if "ves" in runs and "given" in runs:
    v, gv = runs["ves"]["parameters"], runs["given"]["parameters"]
    for key, want in (("x0", 14.0), ("y0", 8.5), ("eta_out", 24.0)):
        if v["vesicle"].attrs[key] != b"auto" or gv["vesicle"].attrs[key] != str(want).rstrip("0").rstrip(".").encode():
            bad("vesicle.%s: %r (auto) and %r (given %g)" % (key, v["vesicle"].attrs[key], gv["vesicle"].attrs[key], want))
        if gv["derived"].attrs[key] != want:
            bad("derived/%s = %r, given %g" % (key, gv["derived"].attrs[key], want))
    if v["derived"].attrs["x0"] != runs["ves"]["parameters/box"].attrs["cells_x"] / 2:
        bad("derived/x0 of an auto x0 is not L_x / 2")
    if v["box"].attrs["cells_x"].dtype.kind != "i" or v["walls"].attrs["enabled"].dtype != bool:
        bad("cells_x or walls.enabled: %s, %s" % (v["box"].attrs["cells_x"].dtype, v["walls"].attrs["enabled"].dtype))
for p in problems:
    print("FAIL", p)
sys.exit(1 if problems else 0)
PY
    if "$pyh5md_py" h5md_check.py ves sol given > h5md.txt 2>&1; then
        pass
        sed 's/^/    /' h5md.txt
    else
        fail "pyh5md and the H5MD 1.1 checks" h5md.txt
    fi
fi

if [ $have_pv -eq 1 ]; then
    cat > xdmf_check.py <<'PY'
import os, sys
import h5py, numpy as np
from paraview import servermanager as sm
from paraview.simple import Delete, XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT
from vtkmodules.numpy_interface import dataset_adapter as dsa

reader, name = sys.argv[1], sys.argv[2]
xdmf = os.path.abspath(name + ".xdmf")
fld = h5py.File(name + ".fields.h5", "r")
out = h5py.File(name + ".h5", "r")
T, lx, ly = fld["fields/density"].shape
names = [k for k in fld["fields"] if fld["fields/" + k].ndim == 3]
problems = []
bad = problems.append

r = XDMFReader(FileNames=[xdmf]) if reader == "XDMFReader" else \
    {"Xdmf3ReaderS": Xdmf3ReaderS, "Xdmf3ReaderT": Xdmf3ReaderT}[reader](FileName=[xdmf])
r.UpdatePipelineInformation()
times = list(r.TimestepValues)
if not np.allclose(times, fld["fields/time"][:], rtol=1e-9, atol=0):
    bad("times %s, the file's %s" % (times, list(fld["fields/time"][:])))

def blocks(o):
    """The leaves of the multiblock, by class: structured grid (the fields), unstructured (ring)."""
    if o.IsA("vtkCompositeDataSet"):
        it = o.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            yield from blocks(it.GetCurrentDataObject())
            it.GoToNextItem()
    else:
        yield o

def inside(px, py, poly):
    """Points (px, py) inside the closed polygon poly [n][2] (even-odd rule)."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    res = np.zeros(px.shape, bool)
    for i in range(len(x)):
        c = ((y[i] > py) != (yn[i] > py)) & (px < (xn[i] - x[i]) * (py - y[i]) / (yn[i] - y[i] + 1e-300) + x[i])
        res ^= c
    return res

mstep = out["particles/membrane/position/step"][:] if "particles/membrane" in out else None
for k, t in enumerate(times[:T]):
    r.UpdatePipeline(t)
    leaves = list(blocks(sm.Fetch(r)))
    grids = [b for b in leaves if b.IsA("vtkStructuredGrid")]
    rings = [b for b in leaves if b.IsA("vtkUnstructuredGrid")]
    if len(grids) != 1 or len(rings) != (1 if mstep is not None else 0):
        bad("slice %d: %d structured grids, %d rings" % (k, len(grids), len(rings)))
        break
    g = dsa.WrapDataObject(grids[0])
    b = grids[0].GetBounds()
    if not np.allclose(b, [0, lx, 0, ly, 0, 0]):
        bad("slice %d: field bounds %s, not [0, %d] x [0, %d] x 0" % (k, b, lx, ly))
    if grids[0].GetNumberOfCells() != lx * ly:
        bad("slice %d: %d cells" % (k, grids[0].GetNumberOfCells()))
    # every cell's value is the file's value of the cell under its centre: X = x, Y = y
    import vtk
    cc = vtk.vtkCellCenters()
    cc.SetInputData(grids[0])
    cc.Update()
    ctr = dsa.WrapDataObject(cc.GetOutput()).Points
    ix, iy = np.floor(ctr[:, 0]).astype(int), np.floor(ctr[:, 1]).astype(int)
    got = sorted(g.CellData.keys())
    if got != sorted(names):
        bad("slice %d: cell arrays %s, the file's %s" % (k, got, sorted(names)))
    for q in names:
        if q not in g.CellData.keys():
            continue
        a = np.asarray(g.CellData[q])
        want = fld["fields/" + q][k][ix, iy]
        if a.shape != (lx * ly,) or not np.array_equal(a, want):
            bad("slice %d: %s has %s values, or not the file's cell by cell" % (k, q, a.shape))
    if not rings:
        continue
    ring = rings[0]
    n = ring.GetNumberOfPoints()
    pts = dsa.WrapDataObject(ring).Points
    cell = ring.GetCell(0)
    if ring.GetNumberOfCells() != 1 or cell.GetCellType() != vtk.VTK_POLYGON or cell.GetNumberOfPoints() != n:
        bad("slice %d: the membrane is not one polygon of its %d points" % (k, n))
    s = np.searchsorted(mstep, fld["fields/step"][k])
    ref = out["particles/membrane/position/value"][s]
    shift = (ref[:, 0] - pts[:, 0]) / lx
    if n != ref.shape[0] or np.abs(pts[:, 2]).max() != 0 or np.abs(pts[:, 1] - ref[:, 1]).max() != 0 \
            or np.ptp(shift) > 1e-9 or abs(shift[0] - round(shift[0])) > 1e-9:
        bad("slice %d: the ring's points are not OUTPUT.h5's at step %d shifted by a multiple of L_x"
            % (k, fld["fields/step"][k]))
    if not (pts[:, 0].min() >= 0 and pts[:, 0].max() <= lx and pts[:, 1].min() >= 0 and pts[:, 1].max() <= ly):
        bad("slice %d: ring outside the field's bounds: x %g..%g, y %g..%g"
            % (k, pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()))
    # the ring encloses the inner fluid: cells with their centre inside hold inner-fluid particles,
    # cells two radii away none
    din = np.asarray(g.CellData["density_inner"])
    inn = inside(ctr[:, 0], ctr[:, 1], pts[:, :2])
    cx, cy = pts[:, 0].mean(), pts[:, 1].mean()
    far = np.hypot(ctr[:, 0] - cx, ctr[:, 1] - cy) > 2 * np.ptp(pts[:, 0])
    if not (din[inn].mean() > 5 and din[far].max() == 0):
        bad("slice %d: inner density %g inside the ring, up to %g far from it" % (k, din[inn].mean(), din[far].max()))
Delete(r)
print("%s %s: %d times, %d fields of %d x %d cells%s" % (reader, name, len(times), len(names), lx, ly,
      ", the ring" if mstep is not None else ""))
for p in problems:
    print("FAIL", p)
sys.exit(1 if problems else 0)
PY
    for name in ves sol; do
        for reader in XDMFReader Xdmf3ReaderS Xdmf3ReaderT; do
            log=$work/$reader.$name.txt
            timeout 120 "$pvpython" --no-mpi xdmf_check.py "$reader" "$name" > "$log" 2>&1
            rc=$?
            # without a message: a reader's warning, error or an HDF5 diagnostic fails the test
            if [ $rc -eq 0 ] && ! grep -Eiq "warn|err|skipping|HDF5-DIAG|signal" "$log"; then
                pass
                sed 's/^/    /' "$log"
            else
                fail "$reader on $name.xdmf (rc $rc)" "$log"
            fi
        done
    done
fi

# tools/paraview_picture.py renders the vesicle run, on a display of an Xvfb of its own: Xvfb picks
# a free display and names it when it is ready (-displayfd); xvfb-run -a can hand over a display
# number just released, whose server then refuses ParaView.
if [ $have_pv -eq 1 ] && command -v Xvfb > /dev/null 2>&1; then
    Xvfb -displayfd 3 -nolisten tcp -screen 0 1600x1200x24 3> display.txt > xvfb.txt 2>&1 &
    xvfb=$!
    for _ in $(seq 100); do [ -s display.txt ] && break; sleep 0.1; done
    DISPLAY=:$(head -n 1 display.txt) timeout 120 "$pvpython" "$here/../tools/paraview_picture.py" \
        ves.xdmf -o "$work/picture.png" > picture.txt 2>&1
    rc=$?
    kill "$xvfb" 2> /dev/null
    wait "$xvfb" 2> /dev/null
    if [ $rc -eq 0 ] && [ -s picture.png ] && grep -q "^wrote .*Xdmf3ReaderS" picture.txt; then
        pass
    else
        fail "tools/paraview_picture.py (rc $rc, display :$(head -n 1 display.txt))" picture.txt
    fi
elif [ $have_pv -eq 1 ]; then
    skipped="$skipped tools/paraview_picture.py (no Xvfb: apt-get install xvfb);"
fi

echo "readers: $passes passed, $fails failed"
[ $fails -eq 0 ] || exit 1
if [ -n "$skipped" ]; then
    echo "skipped:$skipped"
    exit 77
fi
