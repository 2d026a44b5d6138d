"""Benchmark: numpydoc's docstring objects for the site, with the template compiled each time and once (issue 26).

Run ``python benchmarks/bench_docs.py``.  For every public function and class of
``synthesis`` (the names of each module's page, ``docs/apigen.py``) it builds
numpydoc's Sphinx docstring object twice in one run: with numpydoc's own
``get_doc_object`` (a new Jinja environment, the template compiled again, per
docstring) and with ``docs/numpydoc_template.py``'s (the template compiled
once).  It checks that the two render the same reST for every object, and
prints the CPU seconds and their ratio.  The site build calls it about 2000
times (autosummary tables, autodoc entries and signatures).
"""

from __future__ import annotations

import importlib
import inspect
import sys
import time
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"
sys.path.insert(0, str(DOCS))

import apigen  # noqa: E402
from numpydoc.docscrape_sphinx import get_doc_object  # noqa: E402
from numpydoc_template import get_doc_object_once  # noqa: E402


def objects() -> list:
    found = []
    for modname in apigen.module_names():
        module = importlib.import_module(modname)
        for name in apigen.public_names(module):
            obj = getattr(module, name)
            if inspect.isclass(obj) or inspect.isfunction(inspect.unwrap(obj)):
                found.append(obj)
    return found


def rendered(make, found: list) -> tuple[list[str], float]:
    start = time.process_time()
    texts = [str(make(obj, config={"show_class_members": False})) for obj in found]
    return texts, time.process_time() - start


def main() -> None:
    found = objects()
    before, t_before = rendered(get_doc_object, found)
    after, t_after = rendered(get_doc_object_once(), found)
    assert after == before, "the rendered docstrings differ"
    print(f"{len(found)} public functions and classes, the same reST for each")
    print(f"template compiled per docstring {t_before:.2f} s CPU, once {t_after:.2f} s CPU, "
          f"ratio {t_before / t_after:.2f}")


if __name__ == "__main__":
    main()
