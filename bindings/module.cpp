// The compiled module nrplanar._nrplanar; each area binds itself from its own file.
#include "bindings.hpp"

PYBIND11_MODULE(_nrplanar, m) {
  m.doc() = "nrplanar: kinematics, dynamics and simulation of n-R planar manipulators";
  m.attr("__version__") = NRPLANAR_VERSION;  // from pyproject.toml, through CMake
  nrplanar::python::bind_model(m);
  nrplanar::python::bind_algorithms(m);
  nrplanar::python::bind_catalog(m);
  nrplanar::python::bind_sim(m);
  nrplanar::python::bind_world(m);
  nrplanar::python::bind_identification(m);
  nrplanar::python::bind_timing(m);
}
