# Sourced by the CLI tests. check NAME CONDITION evaluates CONDITION (a shell expression) and
# prints "ok NAME" or "FAIL NAME", setting fail=1 on a miss; json FILE EXPR prints a Python
# expression of the JSON file's content `d`.
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
json() { python3 -c "import json,sys; d=json.load(open('$1')); print($2)"; }
