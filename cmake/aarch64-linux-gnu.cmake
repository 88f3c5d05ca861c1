# CMake toolchain file: cross-compiles ViLiVO for aarch64 (arm64) Linux with Debian's
# aarch64-linux-gnu GCC against the sysroot that scripts/install-cross-aarch64.sh makes, and runs the
# test binaries (gtest_discover_tests, ctest) under qemu-aarch64.
#   bash scripts/install-cross-aarch64.sh
#   bash scripts/build.sh build-aarch64 --aarch64      # or by hand:
#   cmake -S . -B build-aarch64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# The sysroot: -DVILIVO_AARCH64_SYSROOT=..., else $VILIVO_AARCH64_SYSROOT, else
# /opt/vilivo-aarch64-sysroot. Every library, header and CMake package comes from the sysroot
# (header-only ones too: the install script puts them there), programs from the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

if(NOT VILIVO_AARCH64_SYSROOT)
  if(DEFINED ENV{VILIVO_AARCH64_SYSROOT} AND NOT "$ENV{VILIVO_AARCH64_SYSROOT}" STREQUAL "")
    set(VILIVO_AARCH64_SYSROOT "$ENV{VILIVO_AARCH64_SYSROOT}")
  else()
    set(VILIVO_AARCH64_SYSROOT /opt/vilivo-aarch64-sysroot)
  endif()
endif()
if(NOT EXISTS "${VILIVO_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu")
  message(FATAL_ERROR "No arm64 sysroot at ${VILIVO_AARCH64_SYSROOT}: run scripts/install-cross-aarch64.sh "
                      "(or set VILIVO_AARCH64_SYSROOT)")
endif()
set(VILIVO_AARCH64_SYSROOT "${VILIVO_AARCH64_SYSROOT}" CACHE PATH "The arm64 sysroot")
# try_compile projects read this file again: hand them the sysroot.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES VILIVO_AARCH64_SYSROOT)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_SYSROOT "${VILIVO_AARCH64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${VILIVO_AARCH64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (osmesa, libdeflate): the host's program, the sysroot's .pc files, their -I/-L paths
# prefixed with the sysroot. Set here, so they hold for every configure run.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${VILIVO_AARCH64_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR}
    "${VILIVO_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${VILIVO_AARCH64_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# Test binaries run under qemu-user, the loader and libraries taken from the sysroot.
find_program(VILIVO_QEMU_AARCH64 qemu-aarch64)
if(NOT VILIVO_QEMU_AARCH64)
  message(FATAL_ERROR "qemu-aarch64 not found: run scripts/install-cross-aarch64.sh (package qemu-user)")
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR "${VILIVO_QEMU_AARCH64};-L;${VILIVO_AARCH64_SYSROOT}")
