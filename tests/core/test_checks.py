"""The shared argument validators and the memory limit refuse what they promise to refuse."""

import math

import numpy as np
import pytest

from spmorph._limits import check_allocation, max_bytes
from spmorph.errors import (
    ConvergenceError,
    OptionError,
    ResourceLimitError,
    SpmorphError,
    TimeLimitError,
    check_integer,
    check_number,
    check_rng,
)


@pytest.mark.parametrize("bad", [True, 1.0, "3", None, np.float64(2.0)])
def test_check_integer_refuses_non_integers(bad):
    with pytest.raises(OptionError, match="k must be an integer"):
        check_integer("k", bad)


def test_check_integer_range_and_numpy_integers():
    assert check_integer("k", np.int32(7), minimum=1, maximum=7) == 7
    with pytest.raises(OptionError, match=r"in \[1, 7\]; got 8"):
        check_integer("k", 8, minimum=1, maximum=7)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, "1.0", True, None, 1 + 2j])
def test_check_number_refuses_non_finite_and_non_numbers(bad):
    with pytest.raises(OptionError, match="tol must be a finite number"):
        check_number("tol", bad)


def test_check_number_bounds_open_and_closed():
    assert check_number("tol", 0, minimum=0) == 0.0
    with pytest.raises(OptionError, match="> 0"):
        check_number("h", 0.0, minimum=0, strict=True)
    with pytest.raises(OptionError, match="<= 1"):
        check_number("p", 1.5, maximum=1)


@pytest.mark.parametrize("bad", ["x", -1, 1.5, True])
def test_check_rng_refuses_bad_seeds(bad):
    with pytest.raises(OptionError, match="rng must be"):
        check_rng("rng", bad)


def test_check_rng_passes_generators_through():
    g = np.random.default_rng(3)
    assert check_rng("rng", g) is g


def test_check_allocation_reads_the_environment(monkeypatch):
    monkeypatch.setenv("SPMORPH_MAX_BYTES", "1000")
    assert max_bytes() == 1000
    check_allocation("a small table", 1000)
    with pytest.raises(
        ResourceLimitError, match="a big table would need 1001 B of memory, more than the limit of 1000 B"
    ) as info:
        check_allocation("a big table", 1001, hint="use fewer rows")
    assert "use fewer rows" in str(info.value)
    assert isinstance(info.value, MemoryError) and isinstance(info.value, SpmorphError)


def test_time_limit_error_is_a_convergence_error():
    assert issubclass(TimeLimitError, ConvergenceError)
