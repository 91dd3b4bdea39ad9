#pragma once
// The engine's part of the binding: trials, the commands and replay files.

#include <pybind11/pybind11.h>

namespace catchsim::python {

void register_engine(pybind11::module_& m);

}  // namespace catchsim::python
