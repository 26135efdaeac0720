// The `mbtrack` Python module: the compiled part (mbtrack._mbtrack); the package's __init__.py
// re-exports it. numpy is imported on first use, not at import.
#include "bindings.h"

PYBIND11_MODULE(_mbtrack, m) {
  m.doc() = "Model-based 3D hand tracking (mbtrack): sequences, trackers, hand-object tracking, rendering, ball fits.";
  mbtrack::python::BindSequence(m);
  mbtrack::python::BindTracker(m);
  mbtrack::python::BindRender(m);
  mbtrack::python::BindHandObject(m);
  auto ball = m.def_submodule("ball", "Bouncing-ball physics: fit a throw to observations.");
  mbtrack::python::BindBall(ball);
}
