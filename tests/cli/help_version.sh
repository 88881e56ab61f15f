# Every tool: --help and --version exit 0, --help ends with sample runs, an unknown flag exits 1
# naming the flag (and suggesting the close one), and a missing input is a usage error.
source "$(dirname "$0")/lib.sh"
for t in $TOOLS; do
  run "$BIN/$t" --help
  expect_rc 0 "$t --help"
  expect_out "Usage: $t" "$t --help shows usage"
  # The last section is the sample runs, and it names the tool.
  last_header=$(grep -E '^[A-Z][a-z ]+:' out.txt | tail -n 1)
  [ "$last_header" = "Examples:" ] && pass "$t --help ends with examples" || fail "$t --help ends with '$last_header'"
  tail -n 1 out.txt | grep -q "^  $t " && pass "$t example runs $t" || fail "$t last line is not a sample run"
  run "$BIN/$t" --version
  expect_rc 0 "$t --version"
  expect_out "$t (idem)" "$t --version names the tool"
  run "$BIN/$t" --frobnicate
  expect_rc 1 "$t unknown flag"
  expect_err "$t: unknown option '--frobnicate'" "$t names the unknown flag"
  run "$BIN/$t" --outptu x
  expect_err "did you mean '--output'?" "$t suggests --output"
  run "$BIN/$t" --print-config
  expect_rc 0 "$t --print-config"
done
for t in segment edt-build assemble-column simulate analyze; do
  run "$BIN/$t" -o x
  expect_rc 1 "$t without input"
  expect_err "expected" "$t says what input it expects"
done
finish
