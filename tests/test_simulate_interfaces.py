"""simulate() takes any controller or reference the issue allows: subclasses, functions, objects."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import pinarm
from pinarm import PID, Controller, Step, simulate
from pinarm.controllers import FunctionController
from pinarm.errors import ConfigurationError
from pinarm.references import FunctionReference

ARM = pinarm.load_arm(gravity=9.8)
TARGET = np.array([0.5, -0.3])
KP, KD = np.array([40.0, 20.0]), np.array([8.0, 4.0])


def _pd(t: float, q: np.ndarray, v: np.ndarray, ref: tuple[Any, Any, Any]) -> list[float]:
    """The PID's law with ki = 0, as a plain function returning a list."""
    return list(KP * (ref[0] - q) - KD * v)


def _run(controller: Any, reference: Any = None, **kw: Any) -> pinarm.SimulationResult:
    return simulate(ARM, controller, reference or Step(TARGET), 0.2, q0=[0.0, 0.0], **kw)


def test_a_plain_function_is_a_controller() -> None:
    """A function f(t, q, v, ref) returning a list runs exactly like the equivalent PID."""
    a, b = _run(_pd), _run(PID(KP, 0.0, KD))
    assert a.success and a.controller == "_pd"
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.tau, b.tau)


def test_a_duck_typed_object_is_reset_before_each_run() -> None:
    """An object with __call__ and reset() (no Controller subclass) is reset, so two runs agree."""

    class Counting:
        def __init__(self) -> None:
            self.calls, self.resets = 0, 0

        def reset(self) -> None:
            self.calls, self.resets = 0, self.resets + 1

        def __call__(self, t: float, q: np.ndarray, v: np.ndarray, ref: Any) -> np.ndarray:
            self.calls += 1
            return np.asarray(_pd(t, q, v, ref)) * (1.0 + 1e-3 * self.calls)

    law = Counting()
    first, second = _run(law), _run(law)
    assert law.resets >= 2 and law.calls == first.t.size
    np.testing.assert_array_equal(first.tau, second.tau)


def test_a_subclass_implements_compute_on_a_ref_sample() -> None:
    """A Controller subclass implements compute(t, q, v, ref), reading ref.q and ref.v, and runs
    exactly like the plain function that unpacks the same sample as a tuple."""

    class ByFields(Controller):
        def compute(self, t: float, q: Any, v: Any, ref: pinarm.RefSample) -> np.ndarray:
            return KP * (ref.q - q) - KD * v

    seen: list[Any] = []

    def by_unpacking(t: float, q: np.ndarray, v: np.ndarray, ref: Any) -> list[float]:
        seen.append(ref)
        q_d, _qd_d, _qdd_d = ref
        return list(KP * (q_d - q) - KD * v)

    a, b = _run(ByFields()), _run(by_unpacking)
    np.testing.assert_array_equal(a.tau, b.tau)
    assert isinstance(seen[-1], pinarm.RefSample) and isinstance(seen[-1], tuple)
    np.testing.assert_array_equal(seen[-1].q, TARGET)


def test_a_subclass_without_compute_cannot_be_built() -> None:
    """Controller is an abstract base class: a subclass without compute (even one with its own
    __call__) cannot be instantiated, and the error names compute."""

    class Empty(Controller):
        pass

    class OnlyCall(Controller):
        def __call__(self, t: float, q: Any, v: Any, ref: Any) -> np.ndarray:
            return np.zeros(2)

    for cls in (Empty, OnlyCall):
        with pytest.raises(TypeError, match=r"abstract.*compute"):
            cls()


def test_setup_runs_once_when_the_size_is_known_and_reset_before_the_run() -> None:
    """simulate() binds (which calls setup(nv) once) and resets before the run; the first checked
    call of an unbound controller calls setup with the size of q."""

    class Recording(Controller):
        def __init__(self) -> None:
            super().__init__()
            self.calls: list[tuple[Any, ...]] = []

        def setup(self, nv: int) -> None:
            self.calls.append(("setup", nv))

        def reset(self) -> None:
            super().reset()
            self.calls.append(("reset",))

        def compute(self, t: float, q: Any, v: Any, ref: pinarm.RefSample) -> np.ndarray:
            return np.zeros(len(v))

    run = Recording()
    assert _run(run).success
    assert run.calls[0] == ("setup", 2) and run.calls[1:] == [("reset",)] * (len(run.calls) - 1)
    by_hand = Recording()
    by_hand(0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], ([0.0] * 3, [0.0] * 3, [0.0] * 3))
    assert by_hand.calls == [("setup", 3)] and by_hand.nv == 3


def test_a_reference_returning_plain_tuples_still_runs() -> None:
    """A Reference subclass whose samples are plain tuples runs like the Step it copies: the
    simulator hands the controller RefSamples all the same."""

    class Plain(pinarm.Reference):
        n = 2

        def __call__(self, t: float) -> Any:
            return TARGET, np.zeros(2), np.zeros(2)

    a, b = _run(PID(KP, 1.0, KD), Plain()), _run(PID(KP, 1.0, KD), Step(TARGET))
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.q_ref, b.q_ref)


@pytest.mark.parametrize("make", [lambda nv: [0.0] * nv, lambda nv: np.zeros(nv, dtype=int)])
def test_a_fast_path_returning_a_non_float_array_is_explained(make: Any) -> None:
    """compute() returning a list or an int array is refused with what it must return instead."""

    class Sloppy(pinarm.ZeroTorque):
        def compute(self, *args: Any) -> Any:
            return make(2)

    with pytest.raises(ConfigurationError, match=r"must be a float64 numpy array of shape \(2,\)"):
        _run(Sloppy())


def test_a_function_reference_runs_like_the_reference_it_copies() -> None:
    """A function t -> (q_d, qd_d, qdd_d) of lists gives the same run as the Step it mimics."""
    zero = [0.0, 0.0]
    a = _run(PID(KP, 1.0, KD), lambda t: (list(TARGET), zero, zero))
    b = _run(PID(KP, 1.0, KD), Step(TARGET))
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.q_ref, b.q_ref)


def test_function_reference_takes_its_size_from_the_first_sample() -> None:
    """FunctionReference probes fn(0.0) for n and returns float64 arrays."""
    ref = FunctionReference(lambda t: ([t, 1, 2], [1, 0, 0], [0, 0, 0]))
    assert ref.n == 3
    q_d, qd_d, _ = ref(0.5)
    assert q_d.dtype == np.float64 and q_d.tolist() == [0.5, 1.0, 2.0] and qd_d[0] == 1.0
    with pytest.raises(ConfigurationError, match="reference"):
        FunctionReference(3.0)  # type: ignore[arg-type]
    with pytest.raises(ConfigurationError, match="controller"):
        FunctionController(3.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("alias", ["semi-implicit", "semi-implicit-euler"])
def test_semi_implicit_names_are_euler(alias: str) -> None:
    """The issue's names for semi-implicit Euler run the "euler" integrator, reported as such."""
    a, b = _run(_pd, integrator=alias), _run(_pd, integrator="euler")
    assert a.integrator == "euler"
    np.testing.assert_array_equal(a.q, b.q)
