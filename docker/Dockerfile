# Lineup on Debian 12: builds the tree and installs it into /opt/lineup.
#   docker build -f docker/Dockerfile -t lineup .
FROM debian:12-slim AS build
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends sudo ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY scripts/setup.sh scripts/packages.txt scripts/
RUN scripts/setup.sh
COPY . .
RUN rm -rf build && LINEUP_BUILD_DIR=/build scripts/build.sh -DLINEUP_BUILD_TESTS=OFF \
    && cmake --install /build --prefix /opt/lineup

FROM debian:12-slim
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libspdlog1.10 libyaml-cpp0.7 iproute2 \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/lineup /opt/lineup
COPY docker/entrypoint.sh /usr/local/bin/lineup-entrypoint
ENV PATH=/opt/lineup/bin:$PATH
ENTRYPOINT ["/usr/local/bin/lineup-entrypoint"]
CMD ["lineup_host", "--config", "/opt/lineup/share/lineup/config/deployments/demo.yaml"]
