"""Shared fixtures of the Python suite (run against the installed `sweptwing` package)."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")

import pytest  # noqa: E402

import sweptwing as sw  # noqa: E402


@pytest.fixture(scope="session")
def lee() -> sw.Case:
    """Lee, Gong & Wong (1997) typical section: U*_L = 6.285092, ω/ω_α = 0.528225."""
    return sw.Case.preset("lee-1997")


@pytest.fixture(scope="session")
def eken() -> sw.Case:
    """Eken & Kaya (2015) Table 1 wing at Λ = 0 with the 3-D lift slope."""
    return sw.Case.preset("eken-kaya-2015")


@pytest.fixture(scope="session")
def lee_branch(lee: sw.Case) -> sw.Branch:
    """The lee-1997 branch to 2.6 U_L: supercritical onset, folds near 2.4 and 1.9."""
    return sw.branch(lee, to=2.6)
