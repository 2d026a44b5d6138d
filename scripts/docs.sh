#!/usr/bin/env bash
# Build the documentation site into docs/_build/html, with warnings as errors.
#   - the docs extra (Sphinx, numpydoc, pydata-sphinx-theme, MyST, myst-nb) into .venv, when missing;
#   - a local copy of MathJax 3 (npm, cached under .cache/mathjax), copied into docs/_static/mathjax/,
#     so that neither the build nor a reader's browser needs the network.
# Extra arguments go to sphinx-build (e.g. -j 2, or -E to rebuild every page).
set -euo pipefail
cd "$(dirname "$0")/.."

[ -x .venv/bin/python ] || python3 -m venv --system-site-packages .venv
# (found, not imported: importing myst_nb alone takes a second; the build imports them anyway)
if ! .venv/bin/python -c 'import importlib.util as u, sys; sys.exit(any(u.find_spec(m) is None for m in ("sphinx", "numpydoc", "myst_nb", "pydata_sphinx_theme")))' 2>/dev/null; then
    echo "docs: installing the docs extra into .venv" >&2
    .venv/bin/python -m pip install -q --disable-pip-version-check -e '.[docs]' 2> >(grep -v "is ignored: it is neither a file nor a directory" >&2)
fi

mathjax=.cache/mathjax/node_modules/mathjax/es5/tex-svg-full.js
if [ ! -f "$mathjax" ]; then
    command -v npm >/dev/null || { echo "docs: npm is needed once to fetch MathJax (apt-get install npm)" >&2; exit 2; }
    echo "docs: fetching MathJax 3 into .cache/mathjax" >&2
    npm install --silent --no-audit --no-fund --prefix .cache/mathjax mathjax@3.2.2 >/dev/null
fi
mkdir -p docs/_static/mathjax
cp -p "$mathjax" docs/_static/mathjax/tex-svg-full.js

exec .venv/bin/python -m sphinx -b html -W --keep-going -n -q docs docs/_build/html "$@"
