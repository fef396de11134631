"""Skip marker of the tests that exist only for the compiled path (numba)."""

import pytest

from engines.mbs.integrator import numba_available

requires_compiled = pytest.mark.skipif(
    not numba_available(), reason="compiled path off: numba not installed or CRANKSIM_NUMBA=0"
)
