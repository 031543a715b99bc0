#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The Debian package of a shared build (cmake/Packaging.cmake), checked as a
# user gets it: cpack -G DEB, the .deb extracted (dpkg-deb -x) into a scratch
# root, its Depends compared with the libraries its ELF files need, then the
# CLI, its plugins, a C consumer, the Python module and the Inkscape extension
# run from that root; lintian without errors. Run by CTest
# (Package.InstallsAndRuns):
#   check_deb.sh BUILD_DIR WORK_DIR [PYTHON_OPTION]
# PYTHON_OPTION: the build's DCURVES_PYTHON; when ON the package must hold the
# Python module. Environment: DCURVES_LIBS and DCURVES_PLUGINS, the file names
# the package must hold (SONAME files, plugins); CC, CMAKE and CPACK (default:
# from PATH).
set -euo pipefail
build=$(realpath "$1")
work=$2
python_option=${3:-OFF}
src=$(realpath "$(dirname "$0")/../..")
cmake=${CMAKE:-cmake}
cpack=${CPACK:-cpack}
cc=${CC:-cc}
fail() { echo "check_deb: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
work=$(realpath "$work")
root=$work/root

# 1. The package, named as Debian does.
(cd "$work" && "$cpack" -G DEB --config "$build/CPackConfig.cmake" -B "$work/cpack" >cpack.log 2>&1) ||
  { cat "$work/cpack.log"; fail "cpack failed"; }
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
deb=$work/cpack/dcurves_${version}_$(dpkg --print-architecture).deb
[ -f "$deb" ] || fail "no $deb (cpack made: $(ls "$work/cpack"))"
echo "package: $deb ($(du -k "$deb" | cut -f1) KiB, $(dpkg-deb -c "$deb" | wc -l) entries)"
dpkg-deb -x "$deb" "$root"
field() { dpkg-deb -f "$deb" "$1"; }
depends=$(field Depends)
echo "Depends: $depends"
[ "$(field Package)" = dcurves ] || fail "Package is '$(field Package)'"
[ "$(field Version)" = "$version" ] || fail "Version is '$(field Version)'"

# 2. The contents: the CLI, libraries, plugins, headers, CMake and pkg-config
#    files, manual, completions, Inkscape extension and Debian's documents.
pc=$(find "$root/usr/lib" -name dcurves.pc -path '*/pkgconfig/*')
[ -n "$pc" ] || fail "no dcurves.pc"
libdir=$(dirname "$(dirname "$pc")")
for f in usr/bin/dcurves usr/include/dcurves/dcurves.h "${libdir#"$root"/}/cmake/dcurves/dcurvesConfig.cmake" \
    usr/share/man/man1/dcurves.1.gz usr/share/man/man1/dcurves-render.1.gz \
    usr/share/bash-completion/completions/dcurves usr/share/zsh/vendor-completions/_dcurves \
    usr/share/fish/vendor_completions.d/dcurves.fish \
    usr/share/inkscape/extensions/dcurves_ext.py usr/share/inkscape/extensions/dcurves_render.inx \
    usr/share/inkscape/extensions/dcurves_vectorize.inx \
    usr/share/doc/dcurves/copyright usr/share/doc/dcurves/changelog.gz \
    usr/share/doc/dcurves/README.md.gz usr/share/doc/dcurves/LICENSE.gz; do
  [ -e "$root/$f" ] || fail "the package lacks /$f"
done
for lib in ${DCURVES_LIBS:?}; do
  [ -e "$libdir/$lib" ] || fail "the package lacks $lib"
done
for p in ${DCURVES_PLUGINS:-}; do
  [ -f "$libdir/dcurves/$p" ] || fail "the package lacks the plugin $p"
done
find "$root/usr/share/man" -type f ! -name '*.gz' | grep . && fail "uncompressed manual pages"

# 3. Depends, checked without dpkg-shlibdeps: every NEEDED library of every
#    ELF file is in the package or in a package that Depends names (dpkg -S),
#    and Depends names nothing else but the Python module's packages.
dep_names=" $(echo "$depends" | tr ',|' '\n' | sed 's/(.*//; s/ //g' | tr '\n' ' ') "
sonames=" "
elfs=()
while IFS= read -r f; do
  if readelf -h "$f" >/dev/null 2>&1; then
    elfs+=("$f")
    s=$(readelf -d "$f" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
    [ -n "$s" ] && sonames+="$s "
  fi
done < <(find "$root" -type f)
echo "ELF files: ${#elfs[@]}"
[ ${#elfs[@]} -gt 0 ] || fail "no ELF files"
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH)
ldcache=$(/sbin/ldconfig -p)
external=()
paths=()
for lib in $(for f in "${elfs[@]}"; do readelf -d "$f" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'; done | sort -u); do
  case "$sonames" in *" $lib "*) continue ;; esac
  path=$(awk -v l="$lib" -v m="/$multiarch/" '$1 == l && index($NF, m) && !n++ { print $NF }' <<<"$ldcache")
  [ -n "$path" ] || fail "$lib (NEEDED) is neither in the package nor installed"
  external+=("$lib")
  paths+=("$path")
done
# One dpkg -S for all (slow per call); usrmerge: dpkg may know /lib or /usr/lib.
candidates() { echo "$1" "$(realpath "$1")" "${1/#\/usr\/lib\//\/lib\/}" "${1/#\/lib\//\/usr\/lib\/}"; }
# shellcheck disable=SC2046
owners=$(dpkg -S $(for p in "${paths[@]}"; do candidates "$p"; done | tr ' ' '\n' | sort -u) 2>/dev/null || true)
needed_pkgs=" "
for i in "${!external[@]}"; do
  lib=${external[$i]}
  pkg=""
  for c in $(candidates "${paths[$i]}"); do
    pkg=$(awk -F': ' -v c="$c" '$2 == c && !n++ { sub(/:.*/, "", $1); print $1 }' <<<"$owners")
    [ -n "$pkg" ] && break
  done
  [ -n "$pkg" ] || fail "$lib (${paths[$i]}) belongs to no package"
  case "$dep_names" in *" $pkg "*) ;; *) fail "$lib is in $pkg, which Depends lacks: $depends" ;; esac
  case "$needed_pkgs" in *" $pkg "*) ;; *) needed_pkgs+="$pkg " ;; esac
done
echo "NEEDED outside the package: ${#external[@]} libraries, from$needed_pkgs"
for d in $dep_names; do
  case "$needed_pkgs" in *" $d "*) continue ;; esac
  case "$d" in python3 | python3-numpy) continue ;; esac
  fail "Depends names $d, which no NEEDED library comes from"
done
# Each dependency is installed here in a version that satisfies it.
# shellcheck disable=SC2086
installed=$(dpkg-query -W -f='${Package} ${Version}\n' $dep_names 2>/dev/null || true)
while read -r rel; do
  ok=0
  IFS='|' read -ra alts <<<"$rel"
  for a in "${alts[@]}"; do
    name=$(echo "$a" | sed 's/(.*//; s/ //g')
    have=$(awk -v n="$name" '$1 == n { print $2 }' <<<"$installed")
    [ -n "$have" ] || continue
    if [[ $a =~ \((.+)\ (.+)\) ]]; then
      dpkg --compare-versions "$have" "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}" && ok=1
    else
      ok=1
    fi
  done
  [ $ok = 1 ] || fail "dependency not satisfied here: $rel"
done < <(echo "$depends" | tr ',' '\n')

# 4. The CLI from the root: its libraries and plugins are the root's ($ORIGIN
#    RUNPATHs, the plugin folder next to libdcurves_core).
unset LD_LIBRARY_PATH DCURVES_PLUGIN_PATH
cli=$root/usr/bin/dcurves
for l in $(ldd "$cli" | awk '/libdcurves_/ { print $3 }'); do
  [ "$(dirname "$(realpath "$l")")" = "$libdir" ] || fail "the CLI loads $l, not the package's"
done
out=$("$cli" --version)
echo "$out"
[[ $out == "dcurves $version"* ]] || fail "unexpected --version"
for p in ${DCURVES_PLUGINS:-}; do
  grep -qF "$libdir/dcurves/$p" <<<"$out" || fail "--version does not find $p in the package"
done
sample=$src/samples/two-sides.svg
"$cli" render "$sample" -w 64 -o "$work/out.png"
# TIFF: through the OpenImageIO plugin, loaded from the package.
LD_DEBUG=files "$cli" render "$sample" -w 64 -o "$work/out.tif" 2>"$work/ld.log"
grep -q "file=$libdir/dcurves/dcurves-oiio.so" "$work/ld.log" || fail "the TIFF output did not load the package's OpenImageIO plugin"
[ "$(head -c 4 "$work/out.tif" | od -An -tx1 | tr -d ' ')" = 49492a00 ] || fail "out.tif is no TIFF"
if [ -f "$libdir/dcurves/dcurves-vision.so" ]; then
  "$cli" vectorize "$work/out.png" -o "$work/vectorized.svg"
  "$cli" validate "$work/vectorized.svg" >/dev/null
fi
echo "CLI: render (PNG, TIFF) and vectorize from the package"

# 5. The README's C program against the root's headers and libraries: through
#    the CMake package and through pkg-config.
"$cmake" -S "$src/tests/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  >"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "the consumer does not configure"; }
grep -q "dcurves_DIR:PATH=$libdir/cmake/dcurves" "$work/consumer/CMakeCache.txt" ||
  fail "find_package(dcurves) did not find the package's config: $(grep dcurves_DIR "$work/consumer/CMakeCache.txt")"
"$cmake" --build "$work/consumer" >>"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "the consumer does not build"; }
first=$("$work/consumer/example" "$sample")
echo "C consumer (CMake): $first"
[[ $first == "$version: "*" curves, 256x"* ]] || fail "unexpected consumer output"
export PKG_CONFIG_PATH=$libdir/pkgconfig
[ "$(realpath "$(pkg-config --variable=includedir dcurves)")" = "$root/usr/include" ] ||
  fail "dcurves.pc's includedir is $(pkg-config --variable=includedir dcurves)"
# shellcheck disable=SC2046
"$cc" -std=c11 "$src/tests/consumer/example.c" -o "$work/example-pc" $(pkg-config --cflags --libs dcurves) \
  -Wl,-rpath,"$libdir"
second=$("$work/example-pc" "$sample")
[ "$second" = "$first" ] || fail "the pkg-config build differs: '$second'"
echo "C consumer (pkg-config): same"

# 6. The Python module, where the package has one, on Debian's interpreter.
site=$root/usr/lib/python3/dist-packages
if compgen -G "$site/dcurves*" >/dev/null; then
  loaded=$(cd "$work" && PYTHONPATH=$site LD_LIBRARY_PATH=$libdir /usr/bin/python3 -c \
    "import dcurves, os; print(os.path.realpath(dcurves.__file__))")
  [[ $loaded == "$site/"* ]] || fail "import dcurves loaded $loaded, not the package's"
  for d in python3 python3-numpy; do
    case "$dep_names" in *" $d "*) ;; *) fail "the package has the Python module but Depends lacks $d" ;; esac
  done
  echo "Python: import dcurves ($loaded)"
elif [[ ${python_option^^} =~ ^(ON|1|TRUE|YES|Y)$ ]]; then
  elsewhere=$(find "$root" -path '*python*' -name 'dcurves*' -prune | sed "s|^$root||" | tr '\n' ' ')
  fail "DCURVES_PYTHON is ON but the package has no dcurves module in /usr/lib/python3/dist-packages${elsewhere:+ (it has: $elsewhere)}"
else
  echo "Python: no module in this build (DCURVES_PYTHON=$python_option)"
fi

# 7. The Inkscape extension from Inkscape's system folder, run as Inkscape
#    runs it, finds the packaged CLI on PATH (where inkex is installed).
inkex=/usr/share/inkscape/extensions
if PYTHONPATH=$inkex /usr/bin/python3 -c "import inkex" 2>/dev/null; then
  (cd "$root/usr/share/inkscape/extensions" && env -u DCURVES PATH="$root/usr/bin:/usr/bin:/bin" \
    PYTHONPATH=$inkex /usr/bin/python3 dcurves_ext.py --effect=render --output="$work/inkscape.svg" "$sample")
  grep -q 'role="preview"' "$work/inkscape.svg" || fail "the extension wrote no preview"
  echo "Inkscape extension: render, with the packaged CLI from PATH"
else
  echo "Inkscape extension: no inkex in $inkex, not run"
fi

# 8. lintian: no errors (its warnings: docs/PACKAGING.md).
if command -v lintian >/dev/null; then
  lintian --tag-display-limit 0 "$deb" >"$work/lintian.log" 2>&1 || true
  cat "$work/lintian.log"
  grep -q '^E: ' "$work/lintian.log" && fail "lintian reports errors"
  echo "lintian: no errors, $(grep -c '^W: ' "$work/lintian.log" || true) warnings"
else
  echo "lintian: not installed, skipped"
fi
echo "check_deb: OK"
