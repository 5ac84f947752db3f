# seampath: one image holding all five service binaries and the web HMI (DESIGN.md §5). The
# service is chosen by the command; deploy/docker-compose.yml runs one container per service.
# How it is built, what is in it and how it is checked: docs/container-image.md.
#
#   docker build -f docker/Dockerfile -t seampath:latest .
#   deploy/build-image.sh          # podman, no Docker engine: base images, build, chroot check
#   docker run --rm -p 8080:8080 seampath:latest        # the orchestrator (the default CMD)
#   docker run --rm seampath:latest seampath-cad --bind 0.0.0.0 --port 8081 \
#       --artifacts-url http://orchestrator:8080
#
# Build argument EXTRA_CA_CERT: a PEM certificate (or several) that apt and npm trust during the
# build, for a network that intercepts TLS (`--build-arg EXTRA_CA_CERT="$(cat ca.pem)"`); it is
# not left in the runtime image.

# ---------------------------------------------------------------------------------------------
# Runtime base: bookworm-slim, curl (the compose health checks) and the unprivileged user. Its
# package list tells the build stage which libraries need not be copied.
# ---------------------------------------------------------------------------------------------
FROM debian:bookworm-slim AS runtime-base

ARG EXTRA_CA_CERT=""
# An ARG, not an ENV: the runtime image's environment stays free of it.
ARG DEBIAN_FRONTEND=noninteractive

COPY docker/extra-ca.sh /usr/local/sbin/seampath-extra-ca
RUN seampath-extra-ca add \
 && apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates curl \
 && seampath-extra-ca remove \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log \
 && rm /usr/local/sbin/seampath-extra-ca

# Unprivileged user; /var/lib/seampath is the orchestrator's data dir (artifact blobs + SQLite
# job DB). Owning it in the image makes a fresh named volume mounted there inherit the owner.
RUN groupadd --system --gid 10001 seampath \
 && useradd --system --uid 10001 --gid 10001 --home-dir /var/lib/seampath --no-create-home \
        --shell /usr/sbin/nologin seampath \
 && install -d -o seampath -g seampath -m 0750 /var/lib/seampath

# ---------------------------------------------------------------------------------------------
# Build stage: toolchain, -dev packages, Node.js + npm for the HMI bundle; Release build of the
# five services and the HMI only (tests, benchmarks and tools/ executables are not built).
# ---------------------------------------------------------------------------------------------
FROM debian:bookworm AS build

ARG EXTRA_CA_CERT=""
ENV DEBIAN_FRONTEND=noninteractive \
    CCACHE_DISABLE=1

# The build subset of deploy/install-deps.sh (which also installs the tests' and benchmarks'
# peers: Open3D, Chromium, wrk, docker-compose, libxml2). GTest and Google Benchmark stay because
# cmake/SeampathDependencies.cmake requires them even with tests off. Keep the two in step.
COPY docker/extra-ca.sh /usr/local/sbin/seampath-extra-ca
RUN seampath-extra-ca add \
 && apt-get update \
 && apt-get install -y --no-install-recommends \
        build-essential cmake ninja-build pkg-config ca-certificates \
        libeigen3-dev libpcl-dev libopencv-dev libassimp-dev \
        libboost-dev libboost-system-dev libboost-program-options-dev \
        nlohmann-json3-dev libembree-dev libnanoflann-dev libvalijson-dev liblzf-dev \
        libsqlite3-dev libspdlog-dev libfmt-dev libexpected-dev libssl-dev \
        libgtest-dev libgmock-dev libbenchmark-dev \
        nodejs npm \
 && seampath-extra-ca add \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /src

# Only the sources the build needs (no .git, no tests/, no local build directories; the
# .dockerignore at the repository root keeps the context small).
COPY CMakeLists.txt ./
COPY cmake cmake
COPY proto-json proto-json
COPY common common
COPY services services
COPY tools tools

# Outside the source tree, so that a build/ directory from a checkout cannot get in the way.
# --as-needed: an executable records only the libraries it uses symbols from (PCL's CMake
# config hands every target its whole VTK link interface), so the runtime closure is smaller.
# npm reads the extra CA through NODE_EXTRA_CA_CERTS (`seampath-extra-ca env` exports it).
RUN eval "$(seampath-extra-ca env)" \
 && cmake -S . -B /build -G Ninja \
        -DCMAKE_BUILD_TYPE=Release \
        -DSEAMPATH_BUILD_TESTS=OFF \
        -DSEAMPATH_BUILD_BENCH=OFF \
        -DSEAMPATH_BUILD_HMI=ON \
        -DCMAKE_EXE_LINKER_FLAGS=-Wl,--as-needed \
 && cmake --build /build --target \
        seampath-orchestrator seampath-cad seampath-scan seampath-registration seampath-export \
        seampath-hmi \
 && mkdir -p /out/bin \
 && for s in orchestrator cad scan registration export; do \
        install -m 0755 -s "/build/services/$s/seampath-$s" /out/bin/; \
    done \
 && test -f /build/services/hmi/dist/index.html \
 && mkdir -p /out/hmi && cp -a /build/services/hmi/dist/. /out/hmi/

# The shared libraries the binaries load, less what the runtime base has (docker/collect-libs.sh).
COPY --from=runtime-base /var/lib/dpkg/status /tmp/runtime-dpkg-status
COPY docker/collect-libs.sh /usr/local/bin/collect-libs
RUN collect-libs /tmp/runtime-dpkg-status /out/root /out/bin/seampath-*

# ---------------------------------------------------------------------------------------------
# Runtime image: the runtime base, the copied libraries, the five binaries and the HMI bundle.
# ---------------------------------------------------------------------------------------------
FROM runtime-base

LABEL org.opencontainers.image.title="seampath" \
      org.opencontainers.image.description="CAD + structured-light scan to verified robot weld program (HTTP/JSON services)"

COPY --from=build /out/root/ /
COPY --from=build /out/bin/ /usr/local/bin/
COPY --from=build /out/hmi/ /usr/local/share/seampath/hmi/

# Fail the image build, not the first container start, if a shared library is missing.
RUN set -e; ldconfig; for b in /usr/local/bin/seampath-*; do \
        if ldd "$b" | grep -q 'not found'; then ldd "$b" | grep 'not found'; exit 1; fi; \
    done; \
    test -f /usr/local/share/seampath/hmi/index.html

# Numeric so that "run as non-root" checks (e.g. Kubernetes runAsNonRoot) can verify it.
USER 10001:10001
WORKDIR /var/lib/seampath

# Listen on all interfaces inside the container (the binaries default to 127.0.0.1).
ENV SEAMPATH_BIND=0.0.0.0
# The orchestrator's web HMI (--hmi-dir); the compute services ignore it. An environment
# variable rather than a CMD flag, so that compose files overriding the command keep the HMI.
ENV SEAMPATH_HMI_DIR=/usr/local/share/seampath/hmi
# glibc's malloc asks for transparent huge pages (read at process start): a 4 KiB page fault
# costs ~15 µs on small VMs, a 2 MiB one ~0.3 µs per 4 KiB (README, Conventions and decisions).
ENV GLIBC_TUNABLES=glibc.malloc.hugetlb=1

# orchestrator, cad, scan, registration, export
EXPOSE 8080 8081 8082 8083 8084

# No wrapper: the command names the service binary. Compose overrides CMD per service.
ENTRYPOINT []
CMD ["seampath-orchestrator", "--bind", "0.0.0.0", "--port", "8080", "--data-dir", "/var/lib/seampath"]
