"""What every area of the package shares: outcomes, stance-map options, broadcasting and
the conversion of the library's errors into ``ValueError``."""

from __future__ import annotations

import enum
import json
from typing import Any, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _native

#: What each outcome means (the library's docs, SPEC section 1).
_OUTCOME_DOCS = {
    "ok": "lifts off with the body rising; the next apex exists, running forwards",
    "reverses": "lifts off rising but bounces backwards: the next apex has a negative speed",
    "descending_liftoff": "lifts off moving down: no next apex (the liftoff state is reported)",
    "falls": "the body reaches the ground, or the leg never returns to its rest length",
    "no_stance": "at touchdown the leg is not compressing (dr/dt >= 0)",
    "no_solution": "an approximate map has no real solution here",
    "invalid_input": "the row breaks a rule (only with invalid='mark'; otherwise ValueError)",
    "error": "the map failed numerically (only with invalid='mark'; otherwise ValueError)",
}


def _outcome_doc() -> str:
    lines = ["What happened in one step: physical outcomes are data, not errors.", ""]
    for code, name in enumerate(_native.OUTCOMES):
        lines.append(f"- ``{name.upper()}`` = {code} (``'{name}'``): {_OUTCOME_DOCS.get(name, '')}")
    lines += [
        "",
        "Compare with the members (``result.outcome == slipmap.Outcome.OK``), not with the",
        "numbers; ``str(member)`` is the name used in the command line's CSV files.",
    ]
    return "\n".join(lines)


# The members come from the library, so that a new outcome reaches Python without an edit here.
Outcome = enum.IntEnum("Outcome", {n.upper(): i for i, n in enumerate(_native.OUTCOMES)})
Outcome.__module__ = "slipmap"
Outcome.__doc__ = _outcome_doc()
Outcome.__str__ = lambda self: self.name.lower()  # type: ignore[method-assign]
Outcome.__repr__ = lambda self: f"Outcome.{self.name}"  # type: ignore[method-assign]


CONVENTIONS = """Conventions (SI units): ``x`` forward, ``y`` up, flat ground at ``y = 0``, the apex at
    ``x = 0``. Leg angles are measured from the vertical and are positive when the toe is
    ahead of the hip (a symmetric stance has ``liftoff_angle == -touchdown_angle``)."""


LOSSES = """Leg losses and actuation (SPEC section 7), all lossless by default:
    ``damping`` c (N s/m, >= 0; the leg force is ``k (l0 - r) - c dr/dt``) or, instead,
    ``damping_ratio`` zeta = c / (2 sqrt(k m)) (>= 0; giving both is a ``ValueError``);
    ``energy_input`` dE (J) that the leg actuator adds in each stance (negative: removes), by a
    stiffness switch at maximum compression; ``liftoff``, when the stance ends:
    ``"rest-length"`` (r = l0, the default) or ``"zero-force"`` (the leg force falls to zero,
    before r = l0 with damping). The ``"exact"`` and ``"damped"`` maps model damping and an
    energy input; the other maps refuse them with a ``ValueError`` naming the method and the
    value."""

#: The liftoff rules (the ``liftoff=`` argument), from the library.
LIFTOFF_RULES = tuple(_native.LIFTOFF_RULES)


def documented(function):
    """Puts the conventions and the losses into ``function``'s docstring (at
    ``{conventions}`` and ``{losses}``)."""
    doc = function.__doc__.replace("{conventions}", CONVENTIONS)
    function.__doc__ = doc.replace("{losses}", LOSSES)
    return function


def as_scalar(name: str, value: Any) -> float:
    """``value`` as one float; ``TypeError`` or ``ValueError`` naming it otherwise."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise type(e)(f"{name} must be a number: {e}") from None
    if array.ndim != 0:
        raise ValueError(f"{name} must be a number, not an array of shape {array.shape}")
    return float(array)


def _liftoff_name(liftoff: Any) -> str:
    if not isinstance(liftoff, str):
        raise TypeError(f"liftoff must be a string ({' or '.join(LIFTOFF_RULES)}), "
                        f"not {type(liftoff).__name__}")
    return liftoff


def loss_args(damping: Any, damping_ratio: Any, energy_input: Any, liftoff: Any) -> dict:
    """The leg's losses as the native functions take them: one number each (``None`` for a
    damping not given); the library checks the values and names the first bad one."""
    return {
        "damping": None if damping is None else as_scalar("damping", damping),
        "damping_ratio": None if damping_ratio is None else as_scalar("damping_ratio",
                                                                      damping_ratio),
        "energy_input": as_scalar("energy_input", energy_input),
        "liftoff": _liftoff_name(liftoff),
    }


def loss_columns(damping: Any, damping_ratio: Any, energy_input: Any,
                 liftoff: Any) -> Tuple[dict, dict]:
    """The leg's losses of the row-wise functions: the named values to broadcast with the
    other columns (``damping``, ``damping_ratio``, ``energy_input``; a damping not given is a
    column of zeros the library does not read), and the native functions' ``losses`` argument,
    which says which damping is given and the liftoff rule."""
    columns = {
        "damping": 0.0 if damping is None else damping,
        "damping_ratio": 0.0 if damping_ratio is None else damping_ratio,
        "energy_input": energy_input,
    }
    given = {
        "damping": None if damping is None else 0.0,
        "damping_ratio": None if damping_ratio is None else 0.0,
        "energy_input": 0.0,
        "liftoff": _liftoff_name(liftoff),
    }
    return columns, given


def outcome_names(codes: Any) -> np.ndarray:
    """The outcome names (``'ok'``, ``'falls'`` ...) of an array of outcome codes."""
    return np.asarray(_native.OUTCOMES, dtype=object)[np.asarray(codes, dtype=np.intp)]


class Method:
    """A stance map: its ``name`` (the ``method=`` argument), its literature ``reference`` and
    its ``options`` with their defaults (the keyword arguments it accepts)."""

    __slots__ = ("name", "reference", "options")

    def __init__(self, name: str, reference: str, options: Mapping[str, Any]):
        self.name = name
        self.reference = reference
        self.options = dict(options)

    def __repr__(self) -> str:
        return f"Method({self.name!r}, options={self.options!r})"


def methods() -> list:
    """The stance maps, as :class:`Method` objects: ``name``, ``reference`` and ``options``
    (keyword arguments of :func:`apex_map` and the other functions, with their defaults)."""
    out = []
    for name, reference, options in _native.methods():
        defaults = {k.replace("-", "_"): v for k, v in json.loads(options).items()}
        out.append(Method(name, reference, defaults))
    return out


def method_args(method: Any, options: Mapping[str, Any]) -> Tuple[str, str]:
    """The method name and its options as the JSON object the library reads (kebab-case keys,
    as in study files)."""
    if not isinstance(method, str):
        raise TypeError(f"method must be a string, not {type(method).__name__}")
    table = {}
    for key, value in options.items():
        if isinstance(value, np.generic):
            value = value.item()
        table[key.replace("_", "-")] = value
    try:
        text = json.dumps(table, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise ValueError(f"options of method {method!r}: {e}") from None
    return method, text


def as_float_arrays(**named: Any) -> Tuple[Tuple[int, ...], list]:
    """Broadcasts the named arguments against each other; returns the common shape and each
    one as a flat, contiguous float64 array (no copy where one already is)."""
    arrays = {}
    for name, value in named.items():
        try:
            arrays[name] = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise type(e)(f"{name} must be a number or an array of numbers: {e}") from None
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise ValueError(f"the arguments do not broadcast to one shape: {shapes}") from None
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1) for a in arrays.values()]
    return shape, flat


def as_vector(name: str, value: Any) -> np.ndarray:
    """``value`` as a 1-D float64 array (a number is one element)."""
    try:
        array = np.atleast_1d(np.asarray(value, dtype=np.float64))
    except (TypeError, ValueError) as e:
        raise type(e)(f"{name} must be a number or a 1-D sequence of numbers: {e}") from None
    if array.ndim != 1:
        raise ValueError(f"{name} must be a number or a 1-D sequence, not of shape {array.shape}")
    return array


def as_count(name: str, value: Any, minimum: int) -> int:
    """``value`` as an integer of at least ``minimum``; ``ValueError`` naming it otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"invalid {name} = {value!r}: must be an integer of at least {minimum}")
    return int(value)


def raise_row_error(first_error: Optional[Tuple[int, str]], shape: Sequence[int]) -> None:
    """Raises the library's message for the first failing row as a ``ValueError``, naming the
    row's index when the arguments are arrays."""
    if first_error is None:
        return
    index, message = first_error
    if len(shape) == 0:
        raise ValueError(message)
    where = tuple(int(i) for i in np.unravel_index(index, tuple(shape)))
    raise ValueError(f"{message} (at index {where if len(where) > 1 else where[0]})")


def scalar_or_array(values: np.ndarray, shape: Sequence[int]) -> Any:
    """``values`` in ``shape``; a NumPy scalar when the shape is ``()``, as NumPy's ufuncs do."""
    values = values.reshape(tuple(shape))
    return values[()] if values.ndim == 0 else values
