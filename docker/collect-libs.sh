#!/usr/bin/env bash
# Build stage helper of docker/Dockerfile: copies the shared libraries that the given binaries load
# (their ldd closure, so exactly what the dynamic loader maps at start) into OUT_ROOT, at the
# paths they have here, except those whose Debian package the runtime base already has installed
# (its dpkg status file is RUNTIME_STATUS). The runtime stage then COPYs OUT_ROOT onto /.
#
#   collect-libs.sh RUNTIME_STATUS OUT_ROOT BINARY...
#
# Why files and not packages: bookworm's libpcl-io1.13 depends on VTK (and libpcl-*'s -dev
# chain on Qt); installing the runtime packages costs ~1.15 GB, while the binaries map ~260 MB.
# Each copied library's package copyright file goes along (/usr/share/doc/<pkg>/copyright), and
# OUT_ROOT/usr/local/share/seampath/runtime-libs.tsv lists soname, path, package and version.
set -euo pipefail

status_file=$1
out=$2
shift 2
[ $# -gt 0 ] || { echo "collect-libs: no binaries given" >&2; exit 2; }

# Packages installed in the runtime base ("Package:" then "Status: install ok installed").
declare -A in_runtime=()
while read -r pkg; do in_runtime[$pkg]=1; done < <(
  awk '/^Package: /{p=$2} /^Status: install ok installed/{print p}' "$status_file")

# Which package owns which library file, from dpkg's file lists in one pass (dpkg-query -S per
# file takes seconds each). bookworm's dpkg database still names some files by their
# pre-usrmerge path (/lib/...) and alternatives (libblas.so.3) by their target: owner() tries
# the path and its target, each with and without /usr.
declare -A owner_of=()
while IFS=$'\t' read -r path pkg; do owner_of[$path]=$pkg; done < <(
  awk '/\/lib.*\.so/ { n = FILENAME; sub(".*/", "", n); sub("\\.list$", "", n); sub(":.*", "", n);
                       print $0 "\t" n }' /var/lib/dpkg/info/*.list)
owner() {
  local p=$1 real cand
  real=$(readlink -f "$p")
  for cand in "$p" "${p#/usr}" "/usr${p#/usr}" "$real" "${real#/usr}" "/usr${real#/usr}"; do
    if [ -n "${owner_of[$cand]:-}" ]; then echo "${owner_of[$cand]}"; return 0; fi
  done
  return 1
}

libs=$(for b in "$@"; do
  if ldd "$b" | grep -q 'not found'; then
    echo "collect-libs: $b: unresolved libraries:" >&2; ldd "$b" | grep 'not found' >&2; exit 1
  fi
  # "libx.so.1 => /path (0x...)" and the loader's own "/lib64/ld-linux-x86-64.so.2 (0x...)".
  ldd "$b" | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}'
done | sort -u)

manifest_dir=$out/usr/local/share/seampath
mkdir -p "$manifest_dir"
manifest=$manifest_dir/runtime-libs.tsv
printf 'soname\tpath\tpackage\tversion\n' > "$manifest"
declare -A extra_dirs=()
copied=0 skipped=0 bytes=0
for p in $libs; do
  pkg=$(owner "$p" || true)
  if [ -n "$pkg" ] && [ -n "${in_runtime[$pkg]:-}" ]; then
    skipped=$((skipped + 1))
    continue
  fi
  # Canonical directory (usrmerge: /lib -> /usr/lib), the file itself under the name the loader
  # asks for (the soname), dereferenced.
  dir=$(readlink -f "$(dirname "$p")")
  name=$(basename "$p")
  install -D -m 0644 "$(readlink -f "$p")" "$out$dir/$name"
  case "$dir" in
    /usr/lib|/usr/lib/x86_64-linux-gnu|/usr/lib64) ;;
    *) extra_dirs[$dir]=1 ;;
  esac
  version=""
  if [ -n "$pkg" ]; then
    version=$(dpkg-query -W -f='${Version}' "$pkg" 2>/dev/null || true)
    doc=/usr/share/doc/${pkg%%:*}/copyright
    if [ -f "$doc" ] && [ ! -e "$out$doc" ]; then install -D -m 0644 "$doc" "$out$doc"; fi
  fi
  printf '%s\t%s\t%s\t%s\n' "$name" "$dir/$name" "${pkg:-unpackaged}" "$version" >> "$manifest"
  copied=$((copied + 1))
  bytes=$((bytes + $(stat -c %s "$out$dir/$name")))
done

# Directories the loader does not search by default (e.g. a package's private lib dir, found
# here through /etc/ld.so.conf.d): name them for ldconfig in the runtime image.
if [ ${#extra_dirs[@]} -gt 0 ]; then
  mkdir -p "$out/etc/ld.so.conf.d"
  printf '%s\n' "${!extra_dirs[@]}" | sort > "$out/etc/ld.so.conf.d/seampath.conf"
fi
echo "collect-libs: copied $copied libraries ($((bytes >> 20)) MiB), $skipped already in the runtime base"
