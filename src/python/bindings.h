// The parts of the `mbtrack` Python module (module.cc puts them together), one per file.
#pragma once

#include <pybind11/pybind11.h>

namespace mbtrack::python {

void BindSequence(pybind11::module_& m);    // read_sequence, Sequence
void BindTracker(pybind11::module_& m);     // HandTracker, TrackResult, Hand
void BindRender(pybind11::module_& m);      // render
void BindHandObject(pybind11::module_& m);  // read_multiview, MultiViewSequence, HandObjectTracker, HandObjectResult
void BindBall(pybind11::module_& ball);     // the mbtrack.ball submodule: fit, read_observations

}  // namespace mbtrack::python
