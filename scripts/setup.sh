#!/usr/bin/env bash
# Set the toolkit up on a Debian machine with Python >= 3.11:
#   - the Debian packages it uses, where missing (graphviz for `dot`,
#     texlive-latex-base for `pdflatex`, poppler-utils for
#     `pdftotext` in the tests, python3-venv for a virtual environment,
#     chromium and chromium-driver for the catalog browser's test, npm for KaTeX);
#   - KaTeX (npm, a pinned version) in .cache/katex/, copied into every catalog's
#     index.html assets by synthesis.browser;
#   - a virtual environment .venv/ with the toolkit and its test tools.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v dot >/dev/null || need+=(graphviz)
command -v pdflatex >/dev/null || need+=(texlive-latex-base)
command -v pdftotext >/dev/null || need+=(poppler-utils)  # the tests read the PDFs' text
command -v rsvg-convert >/dev/null || need+=(librsvg2-bin)  # the gear drawing's PDF for LaTeX
python3 -c 'import ensurepip, venv' 2>/dev/null || need+=(python3-venv)
command -v chromium >/dev/null || need+=(chromium)
command -v chromedriver >/dev/null || need+=(chromium-driver)
command -v npm >/dev/null || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
    sudo=""; [ "$(id -u)" = 0 ] || sudo="sudo"
    echo "setup: installing ${need[*]}" >&2
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

# The venv sees the system's packages; where those include pip, the venv uses it and skips
# ensurepip's copy of pip.
if [ ! -x .venv/bin/python ]; then
    if python3 -m pip --version >/dev/null 2>&1; then
        python3 -m venv --system-site-packages --without-pip .venv
    else
        python3 -m venv --system-site-packages .venv
    fi
fi
# KaTeX and the Python packages download side by side (each mostly waits on the network).
katex=0.16.47  # synthesis.browser copies its dist/ files into catalogs: pinned, so the bytes are the same
katex_job=""
if ! grep -qs "\"version\": \"$katex\"" .cache/katex/node_modules/katex/package.json; then
    npm install --silent --no-audit --no-fund --prefix .cache/katex "katex@$katex" >/dev/null &
    katex_job=$!
fi
# --no-compile: pip compiles the bytecode of what it installs on one core (~20 s of the setup); compileall
# below does it on every core.
.venv/bin/python -m pip install -q --no-compile --disable-pip-version-check -e '.[test,docs]' 2> >(grep -v "is ignored: it is neither a file nor a directory" >&2)
[ -z "$katex_job" ] || wait "$katex_job"
# The bytecode of the venv's packages and of the toolkit, compiled once: where PYTHONDONTWRITEBYTECODE is set (the machine
# the suite was timed on sets it), every process would otherwise compile the modules it imports afresh (~0.1 s of CPU per
# command the tests run for synthesis's alone).
.venv/bin/python -m compileall -q -j 0 .venv/lib/python3*/site-packages synthesis >/dev/null
