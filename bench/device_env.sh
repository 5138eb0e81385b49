# Sourced by the device-machine scripts (docs/performance.md): makes the Vulkan loader available
# from the debs carried in .gl/ when the machine lacks it, and points the loader at NVIDIA's ICD
# where the machine keeps it outside the standard search path.
if ! ldconfig -p | grep -q libvulkan.so.1; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
if [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
