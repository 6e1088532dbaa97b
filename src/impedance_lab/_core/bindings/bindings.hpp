// The nanobind module impedance_lab._engine, one file per submodule (robot, controllers,
// stages, loop), each with its init_* function; module.cpp calls them in order.
#pragma once

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

namespace impedance_lab {

namespace nb = nanobind;

void init_robot(nb::module_& m);
void init_controllers(nb::module_& m);
void init_stages(nb::module_& m);
void init_loop(nb::module_& m);
void init_mujoco(nb::module_& m);  // into loop, after its Plant

}  // namespace impedance_lab

// A read-write field of an options struct, by its C++ name.
#define IL_RW(Class, field) .def_rw(#field, &Class::field)
// The same with its docstring: the field's meaning and unit ([N·s/m], [-]) and shape.
#define IL_RW_DOC(Class, field, doc) .def_rw(#field, &Class::field, doc)
