# Overlay of docker-compose.yml that gives the orchestrator its tokens file as a secret (see the
# header of docker-compose.yml).
version: "3.8"

services:
  orchestrator:
    secrets:
      - tokens

secrets:
  tokens:
    file: ./tokens
