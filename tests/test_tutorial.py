"""The tutorial notebook docs/tutorial.ipynb runs, and its asserting cells are live.

The notebook reproduces the paper's worked example (Eq. 15–17, 19 with Fig. 9,
25, the end-effector sizing and the simulation); each step's cell, tagged
``asserts``, asserts the paper's numbers.  The notebook is executed here with
nbclient on a kernel of the interpreter running the tests (ipykernel's
``python3`` kernel is the running interpreter), so it cannot rot.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "docs" / "tutorial.ipynb"


@pytest.fixture(scope="module")
def kernel():
    """One kernel for this module's runs: its start (ipykernel, then the package's imports) is paid once."""
    from jupyter_client import KernelManager

    km = KernelManager(kernel_name="python3")
    km.start_kernel(cwd=str(ROOT / "docs"))
    yield km
    km.shutdown_kernel(now=True)


def _execute(nb, km) -> None:
    """Run ``nb`` on the kernel ``km``, its user namespace cleared first (``%reset -f``), as a fresh kernel's is."""
    nb.cells.insert(0, nbformat.v4.new_code_cell("%reset -f"))
    client = nbclient.NotebookClient(nb, km=km, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(ROOT / "docs")}})
    try:
        client.execute()
    finally:
        del nb.cells[0]


def _asserting(nb) -> list:
    return [c for c in nb.cells if c.cell_type == "code" and "asserts" in c.metadata.get("tags", [])]


def test_notebook_is_committed_without_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(not c.outputs and c.execution_count is None for c in code)
    # one asserting cell a step: Eq. 15, 16, 17, 19, 25, Fig. 9, Sec. 6, Sec. 7, and the last line
    assert len(_asserting(nb)) == 9


@pytest.mark.slow
def test_tutorial_runs_and_every_asserting_cell_ran(kernel):
    nb = nbformat.read(NOTEBOOK, as_version=4)
    _execute(nb, kernel)  # raises CellExecutionError on the first failing cell
    cells = _asserting(nb)
    assert all(c.execution_count is not None for c in cells)
    assert not [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    last = "".join(o.get("text", "") for o in cells[-1].outputs)
    assert last == "every result of the worked example reproduced\n"
    # Eq. 25's limits as the kernel printed them (the sizing cell's to_text)
    printed = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert "xi1 >= 625/64" in printed and "xi2 >= 3125/256" in printed and "xi3 >= 125/48" in printed
    # issue 30: the senses as every command states them, Eq. 19 in them, and A(N)'s closed form in the same
    # senses with no "between" (one line a facet, lower <= c.tau <= upper)
    assert "motor senses: redefined for drive 2, so that the null vector is positive (Eq. 17)\n" in printed
    assert "-1024*xi2/25 <= tau1 - 8*tau2 <= 192*xi3\n" in printed and "between" not in printed
    assert "omitting drives 1, 2: " in printed


@pytest.mark.slow
def test_the_kernel_is_this_interpreter_and_a_wrong_number_fails(kernel):
    """The kernel runs this venv's package, and the asserts are live: the steps up
    to Eq. 17 with μ changed to a wrong value fail in the Eq. 17 cell."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    eq17 = next(i for i, c in enumerate(nb.cells) if "normalized_null_vector) == [75, 75, 16]" in c.source)
    probe = nbformat.v4.new_code_cell("import sys, synthesis; print(sys.prefix); print(synthesis.__file__)")
    nb.cells = [probe] + nb.cells[: eq17 + 1]
    nb.cells[-1].source = nb.cells[-1].source.replace("[75, 75, 16]", "[75, 75, 15]")
    with pytest.raises(nbclient.exceptions.CellExecutionError, match="AssertionError"):
        _execute(nb, kernel)
    prefix, package = nb.cells[0].outputs[0]["text"].splitlines()
    assert prefix == sys.prefix
    assert Path(package).resolve() == (ROOT / "synthesis" / "__init__.py").resolve()
    before = [c for c in nb.cells[:-1] if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in before)  # the cells before Eq. 17 passed
