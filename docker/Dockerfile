# Jampacker service image. Build from the repository root:
#   scripts/image.sh build                               (podman/buildah; no registry, no engine)
#   docker build -f docker/Dockerfile -t jampacker .     (or: docker compose -f docker/compose.yaml up)
# Both stages start from BASE_IMAGE (default debian:bookworm-slim; scripts/image.sh passes one it
# made from Debian packages) and install their packages with scripts/deps.sh, the same list the
# README uses.
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
WORKDIR /src
COPY scripts/deps.sh scripts/deps.sh
RUN scripts/deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . .
# Only the server binary, Release. A ccache directory mounted at /ccache (scripts/image.sh:
# `buildah bud -v CACHE:/ccache`) makes rebuilds after a source change cheap; without the mount
# ccache stays off.
RUN if [ -d /ccache ]; then export CCACHE_DIR=/ccache CCACHE_BASEDIR=/src; \
    else export CCACHE_DISABLE=1; fi \
 && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release \
 && cmake --build build --target jampacker -j"$(nproc)" \
 && strip build/service/jampacker

FROM ${BASE_IMAGE} AS runtime
COPY scripts/deps.sh /tmp/deps.sh
RUN /tmp/deps.sh runtime && rm -rf /var/lib/apt/lists/* /tmp/deps.sh
RUN groupadd --system --gid 10001 jampacker \
 && useradd --system --uid 10001 --gid jampacker --home-dir /data --shell /usr/sbin/nologin jampacker \
 && mkdir -p /data && chown jampacker:jampacker /data
COPY --from=build /src/build/service/jampacker /usr/local/bin/jampacker
USER jampacker
WORKDIR /data
VOLUME /data
EXPOSE 8080
# docker stop sends SIGTERM; the server finishes or requeues running jobs within --grace-ms (10 s).
STOPSIGNAL SIGTERM
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 \
  CMD curl -fsS http://127.0.0.1:8080/healthz || exit 1
CMD ["jampacker", "serve", "--host", "0.0.0.0", "--port", "8080", "--db", "/data/jampacker.db"]
