"""apex_map and neutral_angle: broadcasting, dtypes, outcomes, errors and options."""

import math

import numpy as np
import pytest

import slipmap
from slipmap._maps import FIELDS
from slipmap import Outcome
from scipy_reference import apex_step



def same(a, b):
    """Equal to the last bit, NaN where the other is NaN."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(np.isnan(a), np.isnan(b)) and np.array_equal(
        a[~np.isnan(a)].view(np.uint64), b[~np.isnan(b)].view(np.uint64))


def test_a_running_step_agrees_with_an_independent_cartesian_integration():
    r = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)
    outcome, x, height, speed = apex_step(1.2, 3.0, 0.25, 500.0)
    assert r.outcome is Outcome.OK and outcome == "ok"
    # SciPy's DOP853 at rtol = atol = 1e-12 is good to about 1e-10 here.
    for ours, theirs in [(r.next_apex_x, x), (r.next_apex_height, height),
                         (r.next_apex_speed, speed)]:
        assert abs(float(ours) - theirs) < 1e-8
    # Flight conserves the horizontal speed; the symmetric-stance convention in the angle.
    assert r.liftoff_vx == r.next_apex_speed
    assert -0.25 < r.liftoff_angle < 0.0


def test_scalars_give_scalars_and_arrays_broadcast():
    r = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)
    assert r.shape == () and isinstance(r.next_apex_height, np.float64)
    heights = np.array([1.1, 1.2, 1.3])[:, None]
    angles = np.linspace(0.1, 0.3, 5)[None, :]
    grid = slipmap.apex_map(heights, 3.0, angles, 500.0, mass=[[1.0]])
    assert grid.shape == (3, 5) and grid.outcome.shape == (3, 5)
    for i in range(3):
        for j in range(5):
            one = slipmap.apex_map(heights[i, 0], 3.0, angles[0, j], 500.0)
            assert grid.outcome[i, j] == one.outcome
            for name in FIELDS:
                assert same(getattr(grid, name)[i, j], getattr(one, name))
    empty = slipmap.apex_map(np.zeros((0, 4)), 3.0, 0.2, 500.0)
    assert empty.shape == (0, 4) and empty.next_apex_x.shape == (0, 4)


def test_shapes_that_do_not_broadcast_are_a_value_error_naming_the_arguments():
    with pytest.raises(ValueError, match=r"apex_height \(2,\).*touchdown_angle \(3,\)"):
        slipmap.apex_map([1.2, 1.3], 3.0, [0.1, 0.2, 0.3], 500.0)


# Angles exact in float32 too, so that every dtype below holds the same numbers.
ANGLES = np.linspace(0.05, 0.35, 7).astype(np.float32).astype(np.float64)


@pytest.mark.parametrize("given", [
    ANGLES.astype(np.float32),
    ANGLES.copy(),
    ANGLES.tolist(),
    np.asfortranarray(np.stack([ANGLES, ANGLES], axis=1))[:, 1],  # strided column
    np.repeat(ANGLES, 2)[::2],  # strided view
    np.asarray(ANGLES, dtype=">f8"),  # big-endian
], ids=["float32", "float64", "list", "column", "strided", "big-endian"])
def test_dtypes_and_layouts_give_the_float64_results(given):
    reference = slipmap.apex_map(1.25, 3.5, ANGLES, 600.0)
    r = slipmap.apex_map(1.25, 3.5, given, 600.0)
    assert all(same(getattr(r, n), getattr(reference, n)) for n in FIELDS)
    assert np.array_equal(r.outcome, reference.outcome)


def test_integer_and_boolean_arguments_are_numbers():
    a = slipmap.apex_map(np.array([2, 3]), 3, 0.2, np.array([500, 800], dtype=np.int32),
                         mass=True)
    b = slipmap.apex_map([2.0, 3.0], 3.0, 0.2, [500.0, 800.0], mass=1.0)
    assert all(same(getattr(a, n), getattr(b, n)) for n in FIELDS)


def test_undefined_fields_are_nan_and_outcomes_are_data():
    # A steep touchdown at speed: the body lifts off moving down.
    r = slipmap.apex_map(1.2, 3.0, 0.0, 300.0)
    assert r.outcome is Outcome.DESCENDING_LIFTOFF
    assert math.isnan(r.next_apex_x) and math.isnan(r.next_apex_height)
    assert not math.isnan(r.liftoff_vy) and r.liftoff_vy <= 0
    # The toe behind the hip while running fast: the leg does not compress.
    r = slipmap.apex_map(1.2, 8.0, -0.5, 500.0)
    assert r.outcome is Outcome.NO_STANCE
    assert all(math.isnan(getattr(r, n)) for n in FIELDS)
    # A very soft leg: the body reaches the ground.
    r = slipmap.apex_map(1.2, 1.0, 0.2, 20.0)
    assert r.outcome is Outcome.FALLS and math.isnan(r.liftoff_angle)
    assert str(Outcome.FALLS) == "falls"
    assert r.names() == "falls"


def test_invalid_values_raise_the_librarys_message_with_the_index():
    with pytest.raises(ValueError, match=r"^invalid stiffness = -3: must be greater than zero$"):
        slipmap.apex_map(1.2, 3.0, 0.25, -3.0)
    with pytest.raises(ValueError, match=r"invalid apex_height = 0.5: must be above the touchdown "
                                         r"height .* \(at index \(1, 0\)\)$"):
        slipmap.apex_map([[1.2], [0.5]], 3.0, 0.25, 500.0)
    with pytest.raises(ValueError, match=r"^invalid mass = NaN: must be a finite number$"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, mass=float("nan"))


def test_invalid_mark_keeps_the_valid_rows():
    r = slipmap.apex_map([1.2, 0.5, 1.2], 3.0, 0.25, [500.0, 500.0, -1.0], invalid="mark")
    assert r.names().tolist() == ["ok", "invalid_input", "invalid_input"]
    assert np.isnan(r.next_apex_x[1:]).all()
    alone = slipmap.apex_map(1.2, 3.0, 0.25, 500.0)
    assert same(r.next_apex_x[0], alone.next_apex_x)
    with pytest.raises(ValueError, match="invalid"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, invalid="ignore")


def test_methods_list_names_references_and_default_options():
    by_name = {m.name: m for m in slipmap.methods()}
    assert set(by_name) == {
        "exact", "geyer", "gravity-corrected", "schwind", "gravity-averaged", "damped"
    }
    assert by_name["exact"].options == {"tolerance": 1e-12}
    assert by_name["schwind"].options["iterations"] == 10
    assert all(m.reference for m in by_name.values())
    for m in by_name.values():
        # Every method runs by name, and with its listed defaults given explicitly.
        a = slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method=m.name)
        b = slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method=m.name, **m.options)
        assert all(same(getattr(a, n), getattr(b, n)) for n in FIELDS), m.name


def test_options_change_the_map_and_bad_options_are_value_errors():
    printed = slipmap.apex_map(1.2, 3.0, 0.3, 500.0, method="schwind")
    turning = slipmap.apex_map(1.2, 3.0, 0.3, 500.0, method="schwind", mean_point="turning-point",
                               iterations=np.int64(10))
    assert printed.next_apex_height != turning.next_apex_height
    exact = slipmap.apex_map(1.2, 3.0, 0.3, 500.0)
    loose = slipmap.apex_map(1.2, 3.0, 0.3, 500.0, tolerance=1e-6)
    assert 0 < abs(loose.next_apex_height - exact.next_apex_height) < 1e-4
    with pytest.raises(ValueError, match="rk4"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method="rk4")
    with pytest.raises(ValueError, match="iteration"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method="schwind", iteration=3)
    with pytest.raises(ValueError, match="iterations = 0"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, method="schwind", iterations=0)
    with pytest.raises(ValueError, match="tolerance"):
        slipmap.apex_map(1.2, 3.0, 0.25, 500.0, tolerance=-1.0)


def test_neutral_angle_gives_a_symmetric_stance():
    angles = slipmap.neutral_angle([1.2, 1.3], [2.0, 4.0], 500.0)
    assert angles.shape == (2,)
    r = slipmap.apex_map([1.2, 1.3], [2.0, 4.0], angles, 500.0)
    np.testing.assert_allclose(r.liftoff_angle, -angles, atol=1e-10)
    # Hopping in place is symmetric at the vertical.
    assert slipmap.neutral_angle(1.2, 0.0, 500.0) == 0.0
    with pytest.raises(ValueError, match="invalid stiffness"):
        slipmap.neutral_angle(1.2, 3.0, [500.0, 0.0])


def test_repr_is_readable():
    assert repr(slipmap.apex_map(1.2, 3.0, 0.25, 500.0)).startswith(
        "ApexMapResult(outcome=ok, next_apex_x=")
    assert repr(slipmap.apex_map(1.2, 3.0, [0.0, 0.25], 300.0)) == (
        "ApexMapResult(shape=(2,), outcomes {descending_liftoff: 1, ok: 1})")
