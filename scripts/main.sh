#!/usr/bin/env bash
# The main job: set up, then build the catalogs and the example report under catalogs/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bin=.venv/bin/synthesis
$bin catalog --dof 2 --out catalogs/2dof
$bin catalog --dof 3 --out catalogs/3dof --jobs 2
# 442 entries with their PDF (issue 16)
$bin catalog --dof 4 --out catalogs/4dof --jobs 2
$bin report examples/experimental-arm.toml --out catalogs/reports/experimental-arm
