#!/usr/bin/env bash
# The main job: set up, then build the catalogs under catalogs/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
for n in 2 3; do
    for format in text json latex; do
        ext=$format; [ "$format" = latex ] && ext=tex; [ "$format" = text ] && ext=txt
        .venv/bin/synthesis enumerate --dof "$n" --format "$format" --out "catalogs/${n}dof/patterns.$ext"
    done
    echo "catalogs/${n}dof: $(.venv/bin/synthesis enumerate --dof "$n" --count | head -1)"
done
