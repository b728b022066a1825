# make distcheck: a tarball that builds and passes its tests from a read-only source.
set -e
cd "$CI_ROOT"
make -j2 distcheck > distcheck.log 2>&1 || { tail -60 distcheck.log; exit 1; }
tail -3 distcheck.log
