"""The compiled module carries its own CVODES (NRPLANAR_STATIC_SUNDIALS, bindings/CMakeLists.txt): no SUNDIALS shared
library among its dependencies nor in the memory of a process that simulates, and none of SUNDIALS's symbols
exported, so that another extension loading the shared SUNDIALS into the same process cannot interpose on ours."""
import os
import pathlib
import re
import subprocess
import sys
import textwrap

import nrplanar._nrplanar as module

MODULE = pathlib.Path(module.__file__).resolve()
# Every SUNDIALS 6 library is libsundials_<name>.so.*; the public C API's prefixes, for the exported symbols.
SUNDIALS_LIBRARY = re.compile(r"libsundials_\w+\.so")
SUNDIALS_SYMBOL = re.compile(r"^(CVode|N_V|SUN|sun|SUNDIALS)")


def readelf(*flags):
    return subprocess.run(["readelf", "-W", *flags, str(MODULE)], check=True, capture_output=True, text=True).stdout


def test_the_module_needs_no_sundials_shared_library():
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^]]+)\]", readelf("-d"))
    assert "libc.so.6" in needed  # the parse found the dynamic section
    assert [lib for lib in needed if SUNDIALS_LIBRARY.match(lib)] == []


def test_the_module_exports_no_sundials_symbol():
    # readelf --dyn-syms columns: Num Value Size Type Bind Vis Ndx Name; Ndx is UND for the imported ones.
    rows = [line.split() for line in readelf("--dyn-syms").splitlines()]
    defined = [row[7] for row in rows if len(row) >= 8 and row[0].endswith(":") and row[6] != "UND"]
    assert "PyInit__nrplanar" in defined
    assert [name for name in defined if SUNDIALS_SYMBOL.match(name)] == []


def test_a_simulating_process_maps_no_sundials_shared_object():
    script = textwrap.dedent("""
        import numpy as np
        import nrplanar as nr
        m = nr.Model.uniform(3, length=0.5, mass=1.0, friction=0.1)
        q0 = np.array([0.3, 0.4, 0.5])
        x0, _, _ = nr.kinmodel(m, q0, np.zeros(3))
        line = nr.LineTask(x0, x0 + [-0.2, 0.1], 0.5, 0.1)
        r = nr.simulate(m, nr.PseudoinverseControl(m, Kp=100, Kv=20), line, 0.5, q0, np.zeros(3), dt=0.05)
        print(r.stats["steps"])
        print(open("/proc/self/maps").read())
    """)
    env = dict(os.environ, PYTHONPATH=str(MODULE.parent.parent))
    out = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True, env=env).stdout
    steps, maps = out.split("\n", 1)
    assert int(steps) > 0  # CVODES ran
    mapped = {line.split()[-1] for line in maps.splitlines() if len(line.split()) >= 6}
    assert str(MODULE) in mapped  # the same module as the test's, and the parse found it
    assert [path for path in mapped if SUNDIALS_LIBRARY.search(path)] == []
