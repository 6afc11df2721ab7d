"""The paper's matrix form k·W and the complex form of a similarity agree (SPEC section 4)."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from inbetweener.core.similarity import carry, paper_matrix, to_complex, to_xy

pt = st.tuples(st.floats(-100, 100), st.floats(-100, 100))


@given(pt, pt, pt, pt, st.lists(pt, min_size=1, max_size=10))
def test_matrix_and_complex_forms_agree(base, tip, q, p, zs) -> None:  # type: ignore[no-untyped-def]
    assume(np.hypot(tip[0] - base[0], tip[1] - base[1]) > 1e-3)
    z = np.array(zs)
    m = carry(to_complex(base), to_complex(tip), to_complex(q), to_complex(p))
    by_complex = to_xy(m * (to_complex(z) - to_complex(base)) + to_complex(q))
    kw = paper_matrix(base, tip, q, p)
    by_matrix = (z - base) @ kw.T + q
    scale = 1 + np.abs([base, tip, q, p]).max() * (1 + np.abs(z).max())
    np.testing.assert_allclose(by_matrix, by_complex, atol=1e-9 * scale)


def test_carry_maps_the_reference_vector_exactly() -> None:
    base, tip, q, p = 1 + 1j, 3 + 2j, -2 + 0j, -2 + 5j
    m = carry(base, tip, q, p)
    assert m * (tip - base) + q == p
    assert m * (base - base) + q == q
