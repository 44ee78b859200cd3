"""Turn metric results, numpy values and NaN into plain JSON-ready Python values."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def to_jsonable(obj: Any) -> Any:
    """Return ``obj`` as nested dicts, lists, str, int, float, bool and None, ready for ``json.dumps``.

    Conversions, applied recursively:

    - a float (Python or numpy) that is NaN or ±inf becomes ``None`` (JSON has no NaN; ``None`` is
      written ``null``), so ``json.dumps(to_jsonable(x), allow_nan=False)`` never fails on numbers;
    - a numpy array becomes a (nested) list, a numpy scalar the matching Python scalar;
    - an object with an ``as_dict()`` method (every pinarm result) becomes that dict, another
      dataclass instance the dict of its fields;
    - a mapping becomes a dict with ``str`` keys, a tuple or list a list.

    Args:
        obj: the value to convert.

    Returns:
        The converted value. Strings, bools, ints and None pass unchanged.

    Raises:
        TypeError: ``obj`` holds a value of a type JSON cannot represent.
    """
    if obj is None or isinstance(obj, (str, bool)):
        return obj
    if isinstance(obj, (int, np.integer)) and not isinstance(obj, np.bool_):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (float, np.floating)):
        value = float(obj)
        return value if math.isfinite(value) else None
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if hasattr(obj, "as_dict") and callable(obj.as_dict):
        return to_jsonable(obj.as_dict())
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return to_jsonable({f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)})
    if isinstance(obj, Mapping):
        return {str(key): to_jsonable(value) for key, value in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(value) for value in obj]
    raise TypeError(f"to_jsonable: cannot represent a {type(obj).__name__} in JSON: {obj!r}")
