# seampath stack: the five services of DESIGN.md §5, one container each, all from one image.
#
#   docker-compose -f deploy/docker-compose.yml up --build -d
#   curl http://localhost:8080/healthz
#
# Only the orchestrator is published (8080). The compute services are reachable from the
# orchestrator by service name on the compose network; they read and write artifacts through
# the orchestrator's artifact API. With no tokens configured the API is open, so publish 8080
# beyond the local host only with tokens set.
#
# Tokens (DESIGN.md §5, issue 7): put a tokens file (lines `token role`, roles operator and
# viewer) beside this file as `tokens`, and start with
#   SEAMPATH_TOKENS_FILE=/run/secrets/tokens SEAMPATH_ARTIFACTS_TOKEN=<an operator token> \
#     docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.tokens.yml up -d
# docker-compose.tokens.yml mounts the file as a secret into the orchestrator; the compute
# services then send SEAMPATH_ARTIFACTS_TOKEN to the orchestrator's artifact API. Unset, both
# are empty and the API stays open.
#
# File format 3.8 (docker-compose 1.29 and Compose v2). 3.x has no `depends_on` health
# conditions: the orchestrator starts after the compute services, not after they are healthy.

version: "3.8"

x-build: &build
  context: ..
  dockerfile: docker/Dockerfile

x-service: &service
  image: seampath:latest
  environment:
    SEAMPATH_ARTIFACTS_TOKEN: ${SEAMPATH_ARTIFACTS_TOKEN:-}
  build: *build
  init: true              # tini as PID 1: forwards SIGTERM, reaps children
  restart: unless-stopped
  read_only: true
  tmpfs:
    - /tmp
  security_opt:
    - no-new-privileges:true
  cap_drop:
    - ALL

x-healthcheck: &healthcheck
  interval: 10s
  timeout: 3s
  retries: 5
  start_period: 10s

services:
  orchestrator:
    <<: *service
    command:
      - seampath-orchestrator
      - --bind
      - 0.0.0.0
      - --port
      - "8080"
      - --data-dir
      - /var/lib/seampath
      - --cad-url
      - http://cad:8081
      - --scan-url
      - http://scan:8082
      - --registration-url
      - http://registration:8083
      - --export-url
      - http://export:8084
    environment:
      SEAMPATH_TOKENS_FILE: ${SEAMPATH_TOKENS_FILE:-}
    ports:
      - "8080:8080"
    volumes:
      - artifacts:/var/lib/seampath
    depends_on:
      - cad
      - scan
      - registration
      - export
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/healthz"]

  cad:
    <<: *service
    command: [seampath-cad, --bind, 0.0.0.0, --port, "8081", --artifacts-url, "http://orchestrator:8080"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8081/healthz"]

  scan:
    <<: *service
    command: [seampath-scan, --bind, 0.0.0.0, --port, "8082", --artifacts-url, "http://orchestrator:8080"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8082/healthz"]

  registration:
    <<: *service
    command: [seampath-registration, --bind, 0.0.0.0, --port, "8083", --artifacts-url, "http://orchestrator:8080"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8083/healthz"]

  export:
    <<: *service
    command: [seampath-export, --bind, 0.0.0.0, --port, "8084", --artifacts-url, "http://orchestrator:8080"]
    healthcheck:
      <<: *healthcheck
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8084/healthz"]

volumes:
  artifacts:
