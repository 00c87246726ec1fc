# Cross toolchain: Debian bookworm aarch64-linux-gnu (Raspberry Pi 4/5 running
# 64-bit Raspberry Pi OS bookworm, Jetson, other ARMv8-A Linux boards).
#   toolchains/make_sysroot.sh arm64 && cmake --preset aarch64
# Baseline: the compiler's default, generic armv8-a (runs on every ARMv8-A
# board and under qemu-aarch64). For one board only, tune with
# -DLOOM_TARGET_CPU=cortex-a72 (Pi 4) or cortex-a76 (Pi 5); see
# loom_cross_common.cmake. qemu's default CPU ("max") runs either.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(LOOM_CROSS_TRIPLET aarch64-linux-gnu)
set(LOOM_CROSS_DEBIAN_ARCH arm64)
set(LOOM_CROSS_QEMU qemu-aarch64-static)
include("${CMAKE_CURRENT_LIST_DIR}/loom_cross_common.cmake")
