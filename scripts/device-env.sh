# Sourced by the scripts that run on a GPU machine (device-run.sh, device-scale-run.sh, device-paper-run.sh), from the
# repository root: unpacks the carried Vulkan loader (.gl/) where the machine has none, puts the bundle's libraries (.devbin/lib) on
# the library path, points Vulkan at the NVIDIA driver when the loader does not find it, and records the GPU in
# "$out/gpu.txt". Expects $out to be set and .devbin/ from scripts/make-device-bundle.sh.
mkdir -p "$out"
# The tests find assets/ and tests/data/ through the source path compiled in (make-device-bundle.sh records it):
# where that path does not exist on this machine, it becomes a link to this checkout.
baked=$(cat .devbin/source_dir 2>/dev/null || echo /work/main)
if [ ! -e "$baked/assets" ]; then mkdir -p "$(dirname "$baked")" && ln -sfn "$PWD" "$baked"; fi
# The CLI tests start the gdmr the build put at build/src/cli/gdmr (compiled in): the bundle's, here.
if [ ! -e "$baked/build/src/cli/gdmr" ]; then mkdir -p "$baked/build/src/cli" && ln -sf "$PWD/.devbin/gdmr" "$baked/build/src/cli/gdmr"; fi
if [ -d .gl ] && ! ldconfig -p | grep -q libvulkan; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
export LD_LIBRARY_PATH="$PWD/.devbin/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export GDMR_ASSETS_DIR="$PWD/assets"
if ! ./.devbin/gdmr --list-devices | grep -qi nvidia && [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/gpu.txt"
./.devbin/gdmr --list-devices | tee -a "$out/gpu.txt"
