#!/usr/bin/env bash
# identity.sh [-c CLEAN_DIR] DIR NAME=[ITEM[,ITEM]...]... [-- COMMAND...]
# The identity of pipeline inputs, one stamp DIR/NAME per NAME: a line per ITEM with its
# absolute path and SHA-256, or, for an ITEM written @PATH, its absolute path only (campaigns:
# big, and make sees their edits through the files rs-parse lists in its stamp). A stamp is
# rewritten only when its identity differs from the stamp's content (or it is absent), so its
# mtime changes only then. COMMAND, if given, runs first when the first NAME's identity
# changed, and a failure leaves that stamp alone (the Makefile extracts the config sections so).
# The Makefile runs this while it is read and makes the stages depend on the stamps: switching
# CONFIG, WORLD, ... to another (even older) file, or to a campaign that shares a folder
# name, re-runs what depends on it, and nothing else. One process per call: make's fixed cost.
# Temporary files that a killed run left in DIR (and in CLEAN_DIR, COMMAND's output) go first.
set -euo pipefail
usage="usage: identity.sh [-c CLEAN_DIR] DIR NAME=[ITEM[,ITEM]...]... [-- COMMAND...]"
clean=()
if [ "${1:-}" = -c ]; then
  clean+=("${2:?$usage}")
  shift 2
fi
dir=${1:?$usage}
shift
clean+=("$dir")
for d in "${clean[@]}"; do
  for f in "$d"/.*.tmp.* "$d"/*.tmp.*; do if [ -e "$f" ]; then rm -f -- "$f"; fi; done
done
names=() specs=() files=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  names+=("${1%%=*}")
  specs+=("${1#*=}")
  IFS=, read -r -a items <<<"${1#*=}"
  for f in "${items[@]}"; do
    [ -z "$f" ] || [ "${f:0:1}" = "@" ] && continue
    if [ ! -f "$f" ]; then
      echo "error: $f: no such file" >&2
      exit 2
    fi
    files+=("$f")
  done
  shift
done
[ "${1:-}" = "--" ] && shift
declare -A hash
if [ ${#files[@]} -gt 0 ]; then
  while read -r h f; do hash[$f]=$h; done < <(sha256sum -- "${files[@]}")
fi
abs() { if [ "${1:0:1}" = / ]; then printf '%s' "$1"; else printf '%s' "$PWD/$1"; fi; }
for i in "${!names[@]}"; do
  id=""
  IFS=, read -r -a items <<<"${specs[$i]}"
  for f in "${items[@]}"; do
    if [ -z "$f" ]; then continue; fi
    if [ "${f:0:1}" = "@" ]; then id+="$(abs "${f:1}")"$'\n'; else id+="$(abs "$f") ${hash[$f]}"$'\n'; fi
  done
  stamp=$dir/${names[$i]}
  old=""
  [ -f "$stamp" ] && { IFS= read -r -d '' old <"$stamp" || true; }
  [ -f "$stamp" ] && [ "$old" = "$id" ] && continue
  if [ "$i" = 0 ] && [ $# -gt 0 ]; then "$@"; fi
  mkdir -p "$dir"
  printf '%s' "$id" >"$stamp.tmp.$$"
  mv -f "$stamp.tmp.$$" "$stamp"
done
