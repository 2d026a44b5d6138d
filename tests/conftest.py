import gc
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import pytest

# The cyclic garbage collector (issue 26).  What the suite imports and collects, and what its session
# and module fixtures and the library's caches keep (test_atlas.py's atlases: ~9000 mechanism graphs),
# lives for the whole run, and Python's full collections walked all of it again and again: 64 s of
# the suite's 750 s of CPU.  So the tests are collected with the collector off; then, once at the
# start and after each test, the garbage is collected and what survives is frozen (gc.freeze), out of
# later collections' reach.  A test's own objects are collected as before.
gc.disable()


def _collect_and_freeze() -> None:
    gc.collect()
    gc.freeze()


@pytest.hookimpl(tryfirst=True)
def pytest_runtestloop(session):
    _collect_and_freeze()
    gc.enable()


@pytest.hookimpl(trylast=True)
def pytest_runtest_teardown(item, nextitem):
    _collect_and_freeze()

EXAMPLE_ARM = Path(__file__).parent.parent / "examples" / "experimental-arm.toml"


@pytest.fixture
def vertical_example(tmp_path):
    """The example spec with its arm in a vertical plane (gravity [0, -9.81]), for the tests of gravity terms.

    The example's arm moves in a horizontal plane (no gravity), so that its default simulation shows the
    torque reversals the redundant drives are for.
    """
    text = EXAMPLE_ARM.read_text()
    old = "gravity = [0, 0] "
    assert text.count(old) == 1
    path = tmp_path / "experimental-arm-vertical.toml"
    path.write_text(text.replace(old, "gravity = [0, -9.81] "))
    return str(path)


README_REQUIREMENT = Path(__file__).parent.parent / "examples" / "requirement-2dof.toml"


@pytest.fixture(scope="session")
def readme_design():
    """``design()`` of examples/requirement-2dof.toml, searched once per process (a frozen DesignResult: read it only)."""
    from synthesis.design import design, read_requirement

    return design(read_requirement(README_REQUIREMENT))

