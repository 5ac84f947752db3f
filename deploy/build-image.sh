#!/usr/bin/env bash
# Builds the seampath container image from docker/Dockerfile with podman (no Docker engine, no
# Docker Hub) and checks it without starting a container (docs/container-image.md):
#
#   1. base images: debian:bookworm and debian:bookworm-slim, made with debootstrap from the
#      Debian mirror and `podman import`ed, unless present in the storage already;
#   2. build: podman build --isolation=chroot -f docker/Dockerfile -t seampath:latest .
#   3. check: podman create + podman mount the image, then under chroot into its root, as the
#      image's user and with the image's environment: each of the five binaries answers --help,
#      starts on a loopback port and answers GET /healthz (200, its service name); the
#      orchestrator serves the HMI bundle at / (200, text/html, the image's index.html);
#   4. prints the image size and the times; on success rewrites docker/image-check.sha256, the
#      hash of the image's inputs that .ci/run compares to decide whether to run this.
#
#   deploy/build-image.sh [--tag seampath:latest] [--storage DIR|system] [--extra-ca FILE|host|none]
#                         [--mirror URL] [--rebuild-base] [--no-build] [--no-stamp]
#   deploy/build-image.sh --inputs-hash     # prints the inputs' hash, builds nothing
#
# --storage: podman's image store (default $SEAMPATH_PODMAN_STORAGE, else
# /var/tmp/seampath-podman; "system" = podman's configured store, e.g. to `podman run` the image
# later). --extra-ca: PEM certificates that apt and npm trust during the build (build argument
# EXTRA_CA_CERT); default "host": the CAs this machine added to its own trust store
# (/usr/local/share/ca-certificates/*.crt), so the build trusts what the host trusts; "none":
# no extra CA. Runs as root (debootstrap, chroot, mounts); installs podman and debootstrap
# with apt-get when missing. Exits non-zero on any failure; leaves no process or mount behind.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
stamp_file=docker/image-check.sha256

# The image's inputs: docker/, deploy/, .dockerignore, the HMI's package.json and lock file,
# every CMakeLists.txt and *.cmake (tracked or untracked-but-not-ignored files; without git every
# such file). The stamp itself is left out.
inputs_hash() {
  cd "$repo"
  {
    if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
      git ls-files -z -c -o --exclude-standard -- docker deploy .dockerignore \
        services/hmi/package.json services/hmi/package-lock.json \
        ':(glob)**/CMakeLists.txt' ':(glob)**/*.cmake'
    else
      find docker deploy -type f -print0
      printf '%s\0' .dockerignore services/hmi/package.json services/hmi/package-lock.json
      find . -path './build*' -prune -o -path ./.git -prune -o -path '*/node_modules' -prune -o \
        -type f \( -name CMakeLists.txt -o -name '*.cmake' \) -printf '%P\0'
    fi
  } | while IFS= read -r -d '' f; do
    if [ -f "$f" ] && [ "$f" != "$stamp_file" ]; then printf '%s\0' "$f"; fi
  done | LC_ALL=C sort -zu | xargs -0 sha256sum | sha256sum | cut -d' ' -f1
}

tag=seampath:latest
storage=${SEAMPATH_PODMAN_STORAGE:-/var/tmp/seampath-podman}
extra_ca=${SEAMPATH_EXTRA_CA:-host}
mirror=http://deb.debian.org/debian
security_mirror=http://deb.debian.org/debian-security
rebuild_base=0 do_build=1 write_stamp=1
while [ $# -gt 0 ]; do
  case "$1" in
    --inputs-hash) inputs_hash; exit 0 ;;
    --tag) tag=$2; shift ;;
    --storage) storage=$2; shift ;;
    --extra-ca) extra_ca=$2; shift ;;
    --mirror) mirror=$2; shift ;;
    --security-mirror) security_mirror=$2; shift ;;
    --rebuild-base) rebuild_base=1 ;;
    --no-build) do_build=0 ;;
    --no-stamp) write_stamp=0 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "build-image: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done

log() { printf '\n==> %s\n' "$*"; }
fail() { echo "build-image: FAILED: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || fail "run as root (debootstrap, chroot and mounts need it)"
case "$extra_ca" in
  none|host) ;;
  *) [ -r "$extra_ca" ] || fail "--extra-ca $extra_ca: no such file"
     grep -q -- '-----BEGIN CERTIFICATE-----' "$extra_ca" || fail "--extra-ca $extra_ca: no PEM certificate" ;;
esac

missing=()
command -v podman >/dev/null || missing+=(podman)
command -v debootstrap >/dev/null || missing+=(debootstrap)
if [ ${#missing[@]} -gt 0 ]; then
  log "installing ${missing[*]} (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# podman with this script's store (or the system's); no systemd here, so cgroupfs and a file
# event log. The store's tmp/ holds the debootstrap trees (large; not /tmp, maybe a small tmpfs).
if [ "$storage" = system ]; then
  pm=(podman)
  work_root=/var/tmp
else
  mkdir -p "$storage"
  storage=$(cd "$storage" && pwd)
  case "$storage/" in "$repo"/*) fail "--storage $storage lies inside the repository" ;; esac
  pm=(podman --root "$storage/root" --runroot "$storage/run" --tmpdir "$storage/libpod"
      --cgroup-manager cgroupfs --events-backend file)
  work_root=$storage/tmp
  mkdir -p "$work_root"
fi
podman() { command "${pm[@]}" "$@"; }

# Everything this script starts or mounts, undone on any exit.
work=$(mktemp -d "$work_root/seampath-image.XXXXXX")
pids=() chroot_mounts=() container=""
cleanup() {
  local rc=$? pid m
  set +e
  for pid in "${pids[@]}"; do
    if kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid" 2>/dev/null; fi
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  for ((i = ${#chroot_mounts[@]} - 1; i >= 0; i--)); do umount "${chroot_mounts[$i]}" 2>/dev/null || umount -l "${chroot_mounts[$i]}"; done
  if [ -n "$container" ]; then
    podman umount "$container" >/dev/null 2>&1
    podman rm -f "$container" >/dev/null 2>&1
  fi
  # debootstrap mounts /proc and /sys in its target while it runs; an interrupted one leaves them.
  findmnt -rn -o TARGET | grep -F "$work/" | sort -r | while read -r m; do umount -l "$m"; done
  rm -rf --one-file-system "$work"
  # podman's overlay driver bind-mounts its own directory (private propagation) and leaves it
  # mounted when podman exits: undo that too (one run of this script per store at a time).
  if [ "$storage" != system ]; then
    findmnt -rn -o TARGET | grep -F "$storage/" | sort -r | while read -r m; do umount "$m" 2>/dev/null || umount -l "$m"; done
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

timing=()
t0=$SECONDS
# The stamp names the inputs as they were when the build read them, not after.
inputs_at_start=$(inputs_hash)

# --- 1. base images ---------------------------------------------------------------------------
make_base() {
  local root=$work/rootfs
  log "base images: debootstrap --variant=minbase bookworm from $mirror"
  debootstrap --variant=minbase bookworm "$root" "$mirror" > "$work/debootstrap.log" 2>&1 || {
    tail -n 30 "$work/debootstrap.log" >&2; fail "debootstrap"; }
  # As Debian's official images: deb822 sources with updates and security, no caches, no lists.
  rm -f "$root/etc/apt/sources.list"
  cat > "$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security_mirror
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  cat > "$root/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache ""; Dir::Cache::srcpkgcache "";
EOF
  echo 'APT::Install-Recommends "false";' > "$root/etc/apt/apt.conf.d/docker-no-recommends"
  echo 'Acquire::Languages "none";' > "$root/etc/apt/apt.conf.d/docker-no-languages"
  # The point release plus bookworm-updates and -security as of today, as the official images.
  mount -t proc proc "$root/proc" && chroot_mounts+=("$root/proc")
  mount --bind /dev "$root/dev" && chroot_mounts+=("$root/dev")
  { chroot "$root" apt-get update -q && DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get -y -q upgrade; } \
    > "$work/upgrade.log" 2>&1 || { tail -n 30 "$work/upgrade.log" >&2; fail "apt-get upgrade of the base"; }
  grep -E '^[0-9]+ upgraded' "$work/upgrade.log" || true
  umount "$root/dev" "$root/proc"
  chroot_mounts=()
  rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/cache/apt/*.bin "$root"/var/lib/apt/lists/* \
         "$root"/var/log/* "$root"/tmp/* "$root"/root/.bash_history
  : > "$root/etc/resolv.conf"; : > "$root/etc/hostname"
  tar -C "$root" --numeric-owner -c . | podman import \
    --change 'CMD ["bash"]' --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    - debian:bookworm >/dev/null
  # slim: as Debian's -slim images, no documentation, man pages or translations (copyright
  # files stay), and dpkg told to leave them out of later installs.
  cat > "$root/etc/dpkg/dpkg.cfg.d/docker" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
  find "$root/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
  find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
  rm -rf "$root"/usr/share/man/* "$root"/usr/share/groff/* "$root"/usr/share/info/* \
         "$root"/usr/share/lintian/* "$root"/usr/share/linda/*
  find "$root/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
  tar -C "$root" --numeric-owner -c . | podman import \
    --change 'CMD ["bash"]' --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    - debian:bookworm-slim >/dev/null
  rm -rf --one-file-system "$root"
}
if [ $rebuild_base -eq 1 ] || ! podman image exists debian:bookworm || ! podman image exists debian:bookworm-slim; then
  make_base
else
  log "base images: debian:bookworm and debian:bookworm-slim present (--rebuild-base makes them anew)"
fi
timing+=("base $((SECONDS - t0)) s")

# --- 2. build ---------------------------------------------------------------------------------
if [ $do_build -eq 1 ]; then
  t=$SECONDS
  build_args=()
  ca_pem=""
  case "$extra_ca" in
    none) ;;
    host) ca_pem=$(find /usr/local/share/ca-certificates -name '*.crt' -type f 2>/dev/null | LC_ALL=C sort |
                   while read -r f; do cat "$f"; echo; done)
          if [ -n "$ca_pem" ]; then
            echo "extra CA: the host's $(grep -c 'BEGIN CERTIFICATE' <<<"$ca_pem") certificate(s) from /usr/local/share/ca-certificates"
          fi ;;
    *) ca_pem=$(cat "$extra_ca"); echo "extra CA: $extra_ca" ;;
  esac
  if [ -n "$ca_pem" ]; then build_args+=(--build-arg "EXTRA_CA_CERT=$ca_pem"); fi
  log "build: podman build --isolation=chroot -f docker/Dockerfile -t $tag ."
  (cd "$repo" && podman build --isolation=chroot --pull=never -f docker/Dockerfile -t "$tag" \
     "${build_args[@]}" .) || fail "podman build"
  timing+=("build $((SECONDS - t)) s")
fi

# --- 3. check ---------------------------------------------------------------------------------
t=$SECONDS
log "check: $tag under chroot in its mounted root"
podman image exists "$tag" || fail "no image $tag"
container=$(podman create --pull=never "$tag")
mnt=$(podman mount "$container")
[ -d "$mnt/usr/local/bin" ] || fail "podman mount gave no image root ($mnt)"
mount -t proc proc "$mnt/proc" && chroot_mounts+=("$mnt/proc")
mount --bind /dev "$mnt/dev" && chroot_mounts+=("$mnt/dev")

user=$(podman image inspect --format '{{.Config.User}}' "$tag")
workdir=$(podman image inspect --format '{{.Config.WorkingDir}}' "$tag")
mapfile -t image_env < <(podman image inspect --format '{{range .Config.Env}}{{println .}}{{end}}' "$tag" | sed '/^$/d')
cmd=$(podman image inspect --format '{{json .Config.Cmd}}' "$tag")
[ -n "$user" ] && [ "${user%%:*}" != 0 ] && [ "${user%%:*}" != root ] || fail "the image runs as root (User '$user')"
echo "user $user, workdir ${workdir:-/}, CMD $cmd"
printf 'env  %s\n' "${image_env[@]}"

# A command in the image as its user, with its environment and working directory. Every step
# execs the next (chroot, env, sh), so a background one's $! is the command's own PID.
image_argv() {
  argv=(chroot --userspec="$user" "$mnt" /usr/bin/env -i "${image_env[@]}"
        /bin/sh -c 'cd "$1" && shift && exec "$@"' sh "${workdir:-/}" "$@")
}
in_image() { local argv; image_argv "$@"; "${argv[@]}"; }
# get URL [BODY_FILE]: GET through the image's own curl (the compose health checks use it);
# prints "CODE CONTENT-TYPE", the body goes to BODY_FILE (a path here, outside the chroot).
get() {
  in_image curl -sS --max-time 10 -w '%{stderr}\n%{http_code} %{content_type}' "$1" \
    > "${2:-/dev/null}" 2> "$work/curl.err" || true
  tail -n 1 "$work/curl.err"
}

failures=0
bad() { echo "  FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "  ok: $*"; }

cmd_bin=$(printf '%s' "$cmd" | sed -n 's/^\["\([^"]*\)".*/\1/p')
[ -n "$cmd_bin" ] && [ -x "$mnt/usr/local/bin/$cmd_bin" ] && ok "CMD names /usr/local/bin/$cmd_bin" || bad "CMD $cmd names no binary in /usr/local/bin"
hmi_dir=$(printf '%s\n' "${image_env[@]}" | sed -n 's/^SEAMPATH_HMI_DIR=//p')
[ -n "$hmi_dir" ] && [ -f "$mnt$hmi_dir/index.html" ] && ok "SEAMPATH_HMI_DIR=$hmi_dir holds index.html" || bad "SEAMPATH_HMI_DIR '$hmi_dir' holds no index.html"

# start SERVICE ARGS...: starts it on 127.0.0.1, an ephemeral port (-> $port), logs in $work.
start() {
  local s=$1; shift
  local argv
  image_argv "seampath-$s" --bind 127.0.0.1 --port 0 "$@"
  "${argv[@]}" > "$work/$s.out" 2> "$work/$s.err" &
  pid=$!
  pids+=("$pid")
  port=""
  for _ in $(seq 300); do
    port=$(sed -n 's/^listening on 127\.0\.0\.1:\([0-9]*\)$/\1/p' "$work/$s.out" | head -n1)
    [ -n "$port" ] && return 0
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  bad "seampath-$s did not start (no 'listening on' line); its stderr:"
  tail -n 20 "$work/$s.err" | sed 's/^/    /'
  return 1
}
# stop: SIGTERM, the drain, and its exit code.
stop() {
  local s=$1 rc=0
  kill -TERM "$pid" 2>/dev/null
  wait "$pid" || rc=$?
  [ $rc -eq 0 ] && ok "seampath-$s stopped on SIGTERM (exit 0)" || bad "seampath-$s exited $rc on SIGTERM"
}
check_service() {
  local s=$1; shift
  echo "seampath-$s"
  local out
  if out=$(in_image "seampath-$s" --help 2>&1) && grep -q "seampath-$s options" <<<"$out"; then
    ok "--help ($(wc -l <<<"$out") lines)"
  else
    bad "--help: $(head -n 3 <<<"$out")"
  fi
  start "$s" "$@" || return 0
  ok "listening on 127.0.0.1:$port"
  local r body=$work/$s.healthz
  r=$(get "http://127.0.0.1:$port/healthz" "$body")
  if [ "${r%% *}" = 200 ] && grep -q "\"service\":\"$s\"" "$body"; then
    ok "GET /healthz: $r $(cat "$body")"
  else
    bad "GET /healthz: '$r' $(head -c 200 "$body" 2>/dev/null)"
  fi
}

check_service orchestrator --data-dir "$workdir"
orch_port=$port orch_pid=$pid
if [ -n "$orch_port" ]; then
  r=$(get "http://127.0.0.1:$orch_port/" "$work/index.html")
  if [ "${r%% *}" = 200 ] && [[ "$r" == *text/html* ]] && cmp -s "$work/index.html" "$mnt$hmi_dir/index.html"; then
    ok "GET /: $r, the image's index.html ($(stat -c %s "$work/index.html") bytes)"
  else
    bad "GET /: '$r' (want 200 text/html and $hmi_dir/index.html)"
  fi
  asset=$(grep -o 'assets/[A-Za-z0-9._-]*\.js' "$work/index.html" | head -n1 || true)
  if [ -n "$asset" ]; then
    r=$(get "http://127.0.0.1:$orch_port/$asset")
    [ "${r%% *}" = 200 ] && ok "GET /$asset: $r" || bad "GET /$asset: '$r'"
  fi
fi
for s in cad scan registration export; do
  check_service "$s" --artifacts-url "http://127.0.0.1:${orch_port:-8080}"
  if [ -n "$port" ]; then stop "$s"; fi
done
if [ -n "$orch_port" ]; then pid=$orch_pid; stop orchestrator; fi
timing+=("check $((SECONDS - t)) s")

size=$(podman image inspect --format '{{.Size}}' "$tag")
log "image $tag: $((size / 1000000)) MB ($size bytes, uncompressed)"
podman images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | sed 's/^/  /'
echo "times: ${timing[*]}"
if [ $failures -gt 0 ]; then
  fail "$failures check(s) failed"
fi
if [ $write_stamp -eq 1 ]; then
  {
    echo "# sha256 of the container image's inputs (deploy/build-image.sh --inputs-hash) when"
    echo "# deploy/build-image.sh last built and checked the image; .ci/run runs it when they differ."
    echo "$inputs_at_start"
  } > "$repo/$stamp_file"
  echo "build-image: wrote $stamp_file ($inputs_at_start)"
  if [ "$(inputs_hash)" != "$inputs_at_start" ]; then
    echo "build-image: note: the inputs changed during this run; the stamp holds their hash at its start" >&2
  fi
fi
echo "build-image: image built and checked"
