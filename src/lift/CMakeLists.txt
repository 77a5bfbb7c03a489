# Lifted view features (tab:foundation-probe): cameras, a CPU z-buffer rasteriser, pixel-to-vertex
# lifting, and the .npy reader for per-vertex features produced elsewhere (DINOv2).
pr_add_module(lift
  SOURCES lift.cpp npy.cpp
  PUBLIC_DEPS pr_core pr_mesh)

