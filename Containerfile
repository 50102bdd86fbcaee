# rotviz in a container: the CLI (render, assemble, diff) and the service (serve) on Mesa's
# software adapters, no GPU needed. Build: `podman build -t rotviz -f Containerfile .` (or docker).
# Run:   `podman run --rm -v "$PWD/out:/out" rotviz render --preset euler-sweep --out /out/sweep`
# Serve: `podman run --rm -p 8080:8080 rotviz serve --listen 0.0.0.0:8080`

FROM docker.io/library/rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked && strip target/release/rotviz

FROM docker.io/library/debian:bookworm-slim
# lavapipe (Vulkan) and llvmpipe (GL/EGL) render on the CPU; ffmpeg only for .webm and .mov.
RUN apt-get update \
 && apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1 libegl1 libgl1-mesa-dri ffmpeg \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/target/release/rotviz /usr/local/bin/rotviz
# Mesa's Vulkan loader wants a runtime directory.
ENV XDG_RUNTIME_DIR=/tmp
USER 65534:65534
WORKDIR /out
EXPOSE 8080
ENTRYPOINT ["rotviz"]
CMD ["--help"]
