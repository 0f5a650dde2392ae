# hyselamd in a container: built from this repository on Debian 12, run
# from the Debian package on Debian 12 slim.
#
#   docker build -f deploy/Dockerfile -t hyselam .
#   docker run -v hyselam-data:/var/lib/hyselam -v /etc/hyselam:/etc/hyselam:ro \
#     -p 50051:50051 hyselam
#
# By default it serves TLS with tokens (mount /etc/hyselam/tls/server.crt,
# server.key and /etc/hyselam/tokens; see docs/security.md). To try it on a
# trusted network without them: `docker run -p 50051:50051 hyselam --insecure`.
#
# Not built in this project's CI (no container runtime there): kept simple.

FROM debian:12-slim AS build
COPY . /src
WORKDIR /src
RUN tools/install-deps.sh \
 && cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DHYSELAM_TESTS=OFF \
 && cmake --build build -j "$(nproc)" \
 && cd build && cpack -G DEB

FROM debian:12-slim
COPY --from=build /src/build/hyselam_*.deb /tmp/
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/hyselam_*.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/hyselam_*.deb \
 && mkdir -p /var/lib/hyselam && chown nobody:nogroup /var/lib/hyselam
USER nobody
VOLUME /var/lib/hyselam
EXPOSE 50051
ENTRYPOINT ["hyselamd", "--listen", "0.0.0.0:50051", "--db", "/var/lib/hyselam/hyselam.db"]
CMD ["--tls-cert", "/etc/hyselam/tls/server.crt", "--tls-key", "/etc/hyselam/tls/server.key", \
     "--tokens", "/etc/hyselam/tokens"]
