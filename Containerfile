# rotviz in a container: the CLI (render, assemble, diff) on Mesa's software adapters, no GPU
# needed. Build: `podman build -t rotviz -f Containerfile .` (or docker build).
# Run:   `podman run --rm -v "$PWD/out:/out" rotviz render --preset euler-sweep --out /out/sweep`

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
ENTRYPOINT ["rotviz"]
CMD ["--help"]
