#!/usr/bin/env bash
# Regenerates the pictures the README and docs/ show (they are committed so the
# README renders without a build). Run after scripts/demo.sh has built the CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
RP=${RP:-build/demo/src/cli/rail_planner}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
$RP render --config config/workshop_demo.yaml --out docs/workshop_demo.svg
$RP plan --config config/workshop_demo.yaml --scenario paper_three_robots --out "$TMP" >/dev/null
cp "$TMP/routes_after.svg" docs/paper_three_robots_routes_after.svg
cp "$TMP/spacetime_before.svg" docs/paper_three_robots_spacetime_before.svg
$RP tdoa-experiment --out docs/uwb --quiet
rm -f docs/uwb/tdoa_experiment.csv
echo "docs figures regenerated"
