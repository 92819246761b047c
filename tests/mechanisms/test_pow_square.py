"""The mechanisms square with ``math.pow(x, 2.0)`` where they wrote ``x ** 2`` (route.py,
follow_route.py): the compiled build calls it natively. It must give the double
``x ** 2`` gives, or a compiled run would differ from a pure one (``x * x`` does not:
libm's ``pow`` is not always correctly rounded)."""

from __future__ import annotations

import math
import random


def test_math_pow_squares_exactly_as_the_power_operator() -> None:
    rng = random.Random(17)
    values = [rng.gauss(0.0, scale) for scale in (1e-3, 1.0, 7.3, 260.0, 1e4) for _ in range(40_000)]
    values += [0.0, -0.0, 1.0, -1.0, 0.1, 1e-300, 1e150]
    assert [v for v in values if math.pow(v, 2.0) != v ** 2] == []
