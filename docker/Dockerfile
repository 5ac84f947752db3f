# seampath: one image holding all five service binaries (DESIGN.md §5). The service is chosen
# by the command; deploy/docker-compose.yml runs one container per service.
#
#   docker build -f docker/Dockerfile -t seampath:latest .
#   docker run --rm -p 8080:8080 seampath:latest        # the orchestrator (the default CMD)
#   docker run --rm seampath:latest seampath-cad --bind 0.0.0.0 --port 8081 \
#       --artifacts-url http://orchestrator:8080

# ---------------------------------------------------------------------------------------------
# Build stage: the full toolchain and -dev packages, Release build, tests and benchmarks off.
# ---------------------------------------------------------------------------------------------
FROM debian:bookworm AS build

ENV DEBIAN_FRONTEND=noninteractive \
    CCACHE_DISABLE=1

WORKDIR /src

# Only the dependency script first, so this (slow) layer is reused until the script changes.
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*

# Only the sources the build needs (no .git, no local build directories; no .dockerignore needed).
COPY CMakeLists.txt ./
COPY cmake cmake
COPY proto-json proto-json
COPY common common
COPY services services

# Build outside the source tree so that a build/ directory copied from a checkout (with its own
# CMakeCache.txt) cannot get in the way.
RUN cmake -S . -B /build -G Ninja \
        -DCMAKE_BUILD_TYPE=Release \
        -DSEAMPATH_BUILD_TESTS=OFF \
        -DSEAMPATH_BUILD_BENCH=OFF \
 && cmake --build /build \
 && mkdir -p /out \
 && for s in orchestrator cad scan registration export; do \
        install -m 0755 -s "/build/services/$s/seampath-$s" /out/; \
    done

# ---------------------------------------------------------------------------------------------
# Runtime stage: only the shared libraries the binaries load, curl for health checks.
# ---------------------------------------------------------------------------------------------
FROM debian:bookworm-slim

LABEL org.opencontainers.image.title="seampath" \
      org.opencontainers.image.description="CAD + structured-light scan to verified robot weld program (HTTP/JSON services)"

ENV DEBIAN_FRONTEND=noninteractive

RUN apt-get update \
 && apt-get install -y --no-install-recommends \
        ca-certificates \
        curl \
        libgomp1 \
        libboost-program-options1.74.0 \
        libboost-system1.74.0 \
        libssl3 \
        libsqlite3-0 \
        libspdlog1.10 \
        libfmt9 \
        libassimp5 \
        libembree3-3 \
        libopencv-core406 \
        libopencv-imgproc406 \
        libopencv-imgcodecs406 \
        libpcl-common1.13 \
        libpcl-io1.13 \
        libpcl-kdtree1.13 \
        libpcl-search1.13 \
        libpcl-features1.13 \
        libpcl-registration1.13 \
 && rm -rf /var/lib/apt/lists/*

# Unprivileged user; /var/lib/seampath is the orchestrator's data dir (artifact blobs + SQLite
# job DB). Owning it in the image makes a fresh named volume mounted there inherit the owner.
RUN groupadd --system --gid 10001 seampath \
 && useradd --system --uid 10001 --gid 10001 --home-dir /var/lib/seampath --no-create-home \
        --shell /usr/sbin/nologin seampath \
 && install -d -o seampath -g seampath -m 0750 /var/lib/seampath

COPY --from=build /out/ /usr/local/bin/

# Fail the image build, not the first container start, if a shared library is missing.
RUN set -e; for b in /usr/local/bin/seampath-*; do \
        if ldd "$b" | grep -q 'not found'; then ldd "$b" | grep 'not found'; exit 1; fi; \
    done

# Numeric so that "run as non-root" checks (e.g. Kubernetes runAsNonRoot) can verify it.
USER 10001:10001
WORKDIR /var/lib/seampath

# Listen on all interfaces inside the container (the binaries default to 127.0.0.1).
ENV SEAMPATH_BIND=0.0.0.0
# glibc's malloc asks for transparent huge pages (read at process start): a 4 KiB page fault
# costs ~15 µs on small VMs, a 2 MiB one ~0.3 µs per 4 KiB (README, Conventions and decisions).
ENV GLIBC_TUNABLES=glibc.malloc.hugetlb=1

# orchestrator, cad, scan, registration, export
EXPOSE 8080 8081 8082 8083 8084

# No wrapper: the command names the service binary. Compose overrides CMD per service.
ENTRYPOINT []
CMD ["seampath-orchestrator", "--bind", "0.0.0.0", "--port", "8080", "--data-dir", "/var/lib/seampath"]
