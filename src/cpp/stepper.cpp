// pinarm._stepper: the plant stepped in compiled code (see src/pinarm/simulation/compiled.py).
#include <nanobind/nanobind.h>

#include <pinocchio/multibody/model.hpp>

namespace nb = nanobind;

NB_MODULE(_stepper, m) {
  m.attr("PINOCCHIO_VERSION") = PINARM_PINOCCHIO_VERSION;
}
