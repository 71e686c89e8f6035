#!/usr/bin/env bash
# scripts/setup against stand-in dpkg-query and apt-get (no root, no network).
# The stand-in dpkg-query behaves like the real one (dpkg 1.21, Debian 12): it prints a
# status line for each known package, "dpkg-query: no packages found matching X" on stderr
# for each unknown one, and exits 1 when any is unknown. The stand-in apt-get records its
# arguments in a log and fails when FAKE_APT_FAIL is set.
# Cases (issue 10): (a) two packages missing -> one update, one install of exactly those
# two, exit 0; (b) none missing -> no apt-get call, one line of output, exit 0;
# (c) apt-get failing -> non-zero exit and a message naming the packages.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
setup="$here/../../scripts/setup"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"

cat > "$work/bin/dpkg-query" <<'STUB'
#!/usr/bin/env bash
# Arguments: -W -f=FORMAT PKG...; packages named in $FAKE_MISSING are unknown to dpkg.
shift 2
rc=0
for p in "$@"; do
  if [[ " $FAKE_MISSING " == *" $p "* ]]; then
    echo "dpkg-query: no packages found matching $p" >&2
    rc=1
  else
    echo "ii  $p:amd64"
  fi
done
exit $rc
STUB
cat > "$work/bin/apt-get" <<'STUB'
#!/usr/bin/env bash
echo "$*" >> "$FAKE_APT_LOG"
if [ -n "${FAKE_APT_FAIL:-}" ] && [ "$1" = install ]; then
  echo "E: Unable to locate package ${@: -1}" >&2
  exit 100
fi
[ "$1" = install ] && for p in "${@:2}"; do [[ $p == -* ]] || echo "Setting up $p (1.0) ..."; done
exit 0
STUB
# Tests run as root or not: make `sudo` a pass-through so the script's choice does not matter.
printf '#!/usr/bin/env bash\nexec "$@"\n' > "$work/bin/sudo"
chmod +x "$work/bin/"*

failures=0
check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; failures=$((failures + 1)); fi
}
run_setup() {  # run_setup CASE -> $work/CASE.out, $work/CASE.apt, status in $work/CASE.rc
  local c=$1
  : > "$work/$c.apt"
  PATH="$work/bin:$PATH" FAKE_APT_LOG="$work/$c.apt" "$setup" > "$work/$c.out" 2>&1
  echo $? > "$work/$c.rc"
}

# (a) two missing
FAKE_MISSING="rviz python3-scipy" run_setup a
check "a: exit 0" test "$(cat "$work/a.rc")" = 0
check "a: one apt-get update" test "$(grep -c '^update' "$work/a.apt")" = 1
check "a: one apt-get install" test "$(grep -c '^install' "$work/a.apt")" = 1
install_pkgs=$(grep '^install' "$work/a.apt" | tr ' ' '\n' | grep -v -e '^-' -e '^install$' | sort | tr '\n' ' ')
check "a: installs exactly the two missing ($install_pkgs)" test "$install_pkgs" = "python3-scipy rviz "
check "a: update before install" test "$(head -n 1 "$work/a.apt" | cut -d' ' -f1)" = update

# (b) none missing
FAKE_MISSING="" run_setup b
check "b: exit 0" test "$(cat "$work/b.rc")" = 0
check "b: no apt-get call" test ! -s "$work/b.apt"
check "b: one line of output" test "$(wc -l < "$work/b.out")" = 1

# (c) apt-get install fails
FAKE_MISSING="rviz python3-scipy" FAKE_APT_FAIL=1 run_setup c
check "c: non-zero exit" test "$(cat "$work/c.rc")" != 0
check "c: message names the packages" grep -q 'could not install: .*rviz.*python3-scipy\|could not install: .*python3-scipy.*rviz' "$work/c.out"
check "c: message quotes apt's error" grep -q 'E: Unable to locate package' "$work/c.out"

if [ $failures -ne 0 ]; then
  echo "--- outputs"; for c in a b c; do echo "[$c] rc=$(cat "$work/$c.rc")"; cat "$work/$c.out"; echo "[$c apt]"; cat "$work/$c.apt"; done
  echo "test_setup: $failures check(s) failed"
  exit 1
fi
echo "test_setup: all checks passed"
