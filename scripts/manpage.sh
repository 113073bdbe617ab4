#!/usr/bin/env bash
# Writes segheap's man page from its own --help texts: help2man over `segheap --help`, with
# a COMMANDS section holding every subcommand's --help. Usage: manpage.sh SEGHEAP OUT.1
set -euo pipefail
segheap=$(realpath "$1") out=$2
include=$(mktemp) bin=$(mktemp -d)
trap 'rm -rf "$include" "$bin"' EXIT
# run as plain `segheap` (its usage lines name the program as it was called)
ln -s "$segheap" "$bin/segheap"
export PATH=$bin:$PATH
segheap=segheap
{
  echo "[COMMANDS]"
  "$segheap" --help | sed -n '/^Subcommands:/,/^$/p' | awk 'NR > 1 && NF { print $1 }' | while read -r cmd; do
    echo ".SS $cmd"
    echo ".nf"
    "$segheap" "$cmd" --help | sed -e 's/\\/\\e/g' -e 's/^\./\\\&./' -e "s/^'/\\\\\&'/"
    echo ".fi"
  done
  echo "[ENVIRONMENT]"
  echo ".TP"
  echo "SEGHEAP_ASSETS"
  echo "the folder of shipped assets (materials, clump templates, profiles, scenarios, heaps); by default"
  echo "EXE/../share/segheap/assets beside the installed executable."
  echo ".TP"
  echo "SEGHEAP_MAX_IMAGE_PIXELS"
  echo "the largest image (in pixels, as its header declares) analyse decodes; default 250 million."
  echo "[EXIT STATUS]"
  echo "0 success, 2 bad input (a one-line message names the file, line or option), 3 the run failed, 1 anything else."
} >"$include"
help2man --no-info --no-discard-stderr --section 1 --name "shape-driven segregation in binary powder heaps" \
  --include "$include" --output "$out.tmp" "$segheap"
mv "$out.tmp" "$out"
