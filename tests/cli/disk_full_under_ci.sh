#!/usr/bin/env bash
# Under CI=true, a disk-full test that cannot mount its tmpfs must fail, not warn and pass.
# Runs the disk-full tests as an unprivileged user (who may not mount) with CI=true and expects
# them to fail with that reason. Usage: disk_full_under_ci.sh BFSIM_TESTS_EXE
set -uo pipefail
exe=$1
out=$(setpriv --reuid=65534 --regid=65534 --clear-groups env CI=true HOME=/tmp "$exe" '[reliability][disk]' 2>&1)
rc=$?
echo "$out" | tail -n 4
if [ $rc -eq 0 ]; then echo "disk_full_under_ci: the disk-full tests passed without a tmpfs under CI=true"; exit 1; fi
n=$(grep -c 'cannot mount a tmpfs under CI=true' <<<"$out")
if [ "$n" -lt 1 ]; then echo "disk_full_under_ci: they failed, but not for want of a tmpfs"; exit 1; fi
echo "disk_full_under_ci: $n disk-full check(s) failed for want of a tmpfs, as they must under CI"
