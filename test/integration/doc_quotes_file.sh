#!/usr/bin/env bash
# doc_quotes_file.sh DOC FILE: the first ```cpp block of DOC equals FILE.
set -eu
doc="$1"; file="$2"
block="$(awk '/^```cpp$/ {on=1; next} /^```$/ && on {exit} on {print}' "$doc")"
if [ "$block" != "$(cat "$file")" ]; then
  echo "FAIL: the first cpp block of $doc differs from $file:"
  diff <(echo "$block") "$file" || true
  exit 1
fi
echo "OK: $doc quotes $file"
