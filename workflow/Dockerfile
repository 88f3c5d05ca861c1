# The image the Kubernetes profile's pods run (docs/workflow.md): Debian 12 with the project's
# packages and a Release build of vilivo at /vilivo, the repository's working directory.
#   docker build -f workflow/Dockerfile -t registry.example.org/vilivo:latest .
#   docker push registry.example.org/vilivo:latest
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /vilivo
# The package list first: a source change does not reinstall the packages.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates && \
    bash scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN bash scripts/build.sh build -DVILIVO_BUILD_TESTS=OFF && rm -rf build/CMakeFiles
CMD ["bash"]
