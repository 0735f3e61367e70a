#!/bin/sh
# expect_output.sh EXPECTED_RC REGEX [--absent ABSENT_REGEX] COMMAND [ARGS...]
# Passes when COMMAND exits with EXPECTED_RC and its stdout+stderr matches REGEX
# (extended regular expression, searched in the whole output as one line), and
# does not match ABSENT_REGEX when given.
expected=$1; regex=$2; shift 2
absent=""
if [ "$1" = "--absent" ]; then absent=$2; shift 2; fi
out=$("$@" 2>&1); rc=$?
printf '%s\n' "$out"
if [ "$rc" -ne "$expected" ]; then echo "expect_output: exit code $rc, expected $expected"; exit 1; fi
if ! printf '%s' "$out" | tr '\n' ' ' | grep -Eq -- "$regex"; then echo "expect_output: output does not match /$regex/"; exit 1; fi
if [ -n "$absent" ] && printf '%s' "$out" | tr '\n' ' ' | grep -Eq -- "$absent"; then
  echo "expect_output: output matches /$absent/, which must be absent"; exit 1
fi
echo "expect_output: ok"
