#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the installed binary run from another folder: a render of an
# installed scene (with its mesh), `bench --tiny` finding the installed scenes, the man page, the docs, the Python
# package on the PYTHONPATH the README names; and a copy of the binary with no share folder saying `--scenes DIR`.
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >/dev/null
bin=$prefix/bin/conetrace
share=$prefix/share/conetrace/scenes
[[ -x $bin ]] || fail "no $bin"
[[ -f $prefix/share/doc/conetrace/README.md ]] || fail "no README in share/doc/conetrace"
[[ -f $prefix/share/doc/conetrace/scene-format.md ]] || fail "no docs in share/doc/conetrace"

mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$bin" render "$share/bunny.json" --width 48 --height 27 -o bunny.png --quiet || fail "render of the installed bunny failed"
[[ -s bunny.png ]] || fail "no bunny.png"

"$bin" bench --tiny --out bench-out 2>bench.err >bench.out || { cat bench.err >&2; fail "bench --tiny failed"; }
grep -qF "scenes from $share" bench.err || { cat bench.err >&2; fail "bench did not use the installed scenes"; }
[[ -s bench-out/report.md ]] || fail "bench wrote no report.md"

page=$prefix/share/man/man1/conetrace.1
[[ -f $page ]] || fail "no man page at $page"
MANPAGER=cat MANWIDTH=100 man -l "$page" >man.txt 2>man.err || { cat man.err >&2; fail "man -l failed"; }
for want in "conetrace - soft shadows" "Usage: conetrace render" "--stats-json" "Usage: conetrace bench" "EXIT STATUS"; do
  grep -qF -- "$want" man.txt || fail "the man page lacks '$want'"
done

# The installed Python package, when the build has one, imported with the PYTHONPATH the README gives.
if [[ -d $build/python/conetrace ]]; then
  documented=$(grep -o 'PYTHONPATH=PREFIX/[^ `]*' "$prefix/share/doc/conetrace/README.md" | head -n 1) ||
    fail "the README names no PYTHONPATH=PREFIX/... for the Python package"
  pkg=${documented#PYTHONPATH=}
  pkg=$prefix${pkg#PREFIX}
  [[ -d $pkg/conetrace ]] || fail "the README's PYTHONPATH $pkg holds no conetrace package"
  PYTHONPATH=$pkg /usr/bin/python3 -c "
import conetrace
image, stats = conetrace.render('$share/three-spheres.json', width=32, height=18, spp=1)
assert image.shape == (18, 32, 3) and stats['width'] == 32, (image.shape, stats)
" || fail "the installed Python package does not render"
fi

# A copied binary has no share folder beside it and is outside the build folder: it must say how to fix that.
mkdir lone
cp "$bin" lone/conetrace
set +e
lone/conetrace bench --tiny --out lone-out 2>lone.err
code=$?
set -e
[[ $code -eq 2 ]] || fail "bench without scenes exited $code, expected 2"
grep -qF -- "--scenes DIR" lone.err || { cat lone.err >&2; fail "bench without scenes did not mention --scenes DIR"; }
echo "install_test: ok"
