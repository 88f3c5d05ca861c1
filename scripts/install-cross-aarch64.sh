#!/usr/bin/env bash
# Sets up the aarch64 (arm64) cross build: Debian's cross toolchain and qemu-user on the host, and an
# arm64 sysroot with the -dev packages ViLiVO links against (cmake/aarch64-linux-gnu.cmake uses it).
# Non-interactive and idempotent: a host package already installed is not touched, and the sysroot
# is rebuilt only when its stamp file (the package list below) differs.
#   bash scripts/install-cross-aarch64.sh      # then: bash scripts/build.sh build-aarch64 --aarch64
# Environment:
#   VILIVO_AARCH64_SYSROOT  where the sysroot goes (default /opt/vilivo-aarch64-sysroot)
#   VILIVO_AARCH64_MIRROR   Debian mirror (default http://deb.debian.org/debian; security updates
#                           come from VILIVO_AARCH64_SECURITY, default http://deb.debian.org/debian-security)
#
# The arm64 -dev packages cannot be installed next to the amd64 ones (multiarch conflicts), so they
# are extracted into a directory with `mmdebstrap --variant=extract`: apt resolves the dependency
# closure, dpkg-deb unpacks it, and no maintainer script runs (nothing is executed for arm64). What
# those scripts would have done and the build needs is redone here: the BLAS/LAPACK alternatives
# symlinks, absolute symlinks made relative, absolute library paths in CMake export files made
# relative to the sysroot, and OpenCV's CMake config (it ships in libopencv-dev, which depends on
# every OpenCV module down to VTK and GDAL: only its CMake files are unpacked, trimmed to the modules
# present). About 200 MB downloaded, 420 packages, 0.8 GB unpacked, a minute.
set -euo pipefail

SYSROOT="${VILIVO_AARCH64_SYSROOT:-/opt/vilivo-aarch64-sysroot}"
MIRROR="${VILIVO_AARCH64_MIRROR:-http://deb.debian.org/debian}"
SECURITY="${VILIVO_AARCH64_SECURITY:-http://deb.debian.org/debian-security}"
SUITE=bookworm
TRIPLET=aarch64-linux-gnu
SYSROOT="$(realpath -m "$SYSROOT")"
if [ "$SYSROOT" = / ]; then echo "install-cross-aarch64: refusing sysroot /" >&2; exit 1; fi

HOST_PACKAGES=(
  g++-aarch64-linux-gnu    # the cross compiler (GCC 12, as the native one)
  qemu-user                # qemu-aarch64: runs the test binaries (CMAKE_CROSSCOMPILING_EMULATOR)
  mmdebstrap debian-archive-keyring   # builds the sysroot
  cmake ninja-build pkg-config
)
# The arm64 packages of the sysroot: what scripts/install-deps.sh installs for building, less the
# tools, and OpenCV as its modules' -dev packages. The header-only ones (Eigen, nlohmann-json, CLI11,
# tinygltf, stb) are here too, so that the toolchain file searches the sysroot only.
SYSROOT_PACKAGES=(
  libc6-dev
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-calib3d-dev
  libopencv-features2d-dev libopencv-flann-dev libopencv-dnn-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev libembree-dev libosmesa6-dev libtinygltf-dev libstb-dev
  libceres-dev
  libssl-dev libpng-dev zlib1g-dev libdeflate-dev
  libhwy-dev
)
FORMAT=1   # bump when the post-processing below changes: forces a rebuild of existing sysroots
STAMP_NAME=.vilivo-sysroot-stamp

export DEBIAN_FRONTEND=noninteractive

missing=()
for p in "${HOST_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
stamp_text() {
  printf 'format %s\nsuite %s\nmirror %s\nsecurity %s\n' "$FORMAT" "$SUITE" "$MIRROR" "$SECURITY"
  printf '%s\n' "${SYSROOT_PACKAGES[@]}"
}
sysroot_ok=false
if [ -f "$SYSROOT/$STAMP_NAME" ] && [ "$(cat "$SYSROOT/$STAMP_NAME")" = "$(stamp_text)" ]; then
  sysroot_ok=true
fi
if [ ${#missing[@]} -eq 0 ] && $sysroot_ok; then
  echo "install-cross-aarch64: ${#HOST_PACKAGES[@]} host packages present, sysroot $SYSROOT up to date (${#SYSROOT_PACKAGES[@]} packages)"
  exit 0
fi
# The rest needs root (apt, mmdebstrap's root mode, a sysroot owned by root).
if [ "$(id -u)" -ne 0 ]; then
  exec sudo VILIVO_AARCH64_SYSROOT="$SYSROOT" VILIVO_AARCH64_MIRROR="$MIRROR" \
       VILIVO_AARCH64_SECURITY="$SECURITY" bash "$0" "$@"
fi

# --- host packages -------------------------------------------------------------------------------
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-cross-aarch64: installing ${#missing[@]} host packages: ${missing[*]}"
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if $sysroot_ok; then
  echo "install-cross-aarch64: sysroot $SYSROOT up to date (${#SYSROOT_PACKAGES[@]} packages)"
  exit 0
fi

# --- sysroot -------------------------------------------------------------------------------------
start=$(date +%s)
tmp="$SYSROOT.tmp.$$"
rm -rf "$tmp"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$(dirname "$SYSROOT")"
echo "install-cross-aarch64: creating the arm64 sysroot in $SYSROOT (${#SYSROOT_PACKAGES[@]} packages and their dependencies)"

include=$(IFS=,; echo "${SYSROOT_PACKAGES[*]}")
# The extract hook runs after the packages are unpacked and before apt's files are removed: it
# fetches libopencv-dev (for its CMake files only) with mmdebstrap's own apt configuration.
# shellcheck disable=SC2016  # expanded by the hook's shell
opencv_hook='mkdir -p "$1/var/cache/vilivo" && cd "$1/var/cache/vilivo" &&
  APT_CONFIG="$MMDEBSTRAP_APT_CONFIG" apt-get download -qq -o APT::Sandbox::User=root libopencv-dev'
log="$(mktemp)"
if ! mmdebstrap --quiet --variant=extract --architectures=arm64 --include="$include" \
      --setup-hook=/usr/share/mmdebstrap/hooks/merged-usr/setup00.sh \
      --extract-hook="$opencv_hook" \
      --skip=cleanup/apt/cache \
      "$SUITE" "$tmp" \
      "deb $MIRROR $SUITE main" "deb $MIRROR $SUITE-updates main" \
      "deb $SECURITY $SUITE-security main" >"$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  echo "install-cross-aarch64: mmdebstrap failed" >&2
  exit 1
fi
rm -f "$log"

archives="$tmp/var/cache/apt/archives"
download=$(du -sm "$archives" | cut -f1)
ndebs=$(find "$archives" -name '*.deb' | wc -l)
lib="$tmp/usr/lib/$TRIPLET"

# 1. The update-alternatives links of the postinst scripts (liblapack.so, libblas.so.3, ...): for
#    each link the highest-priority target that exists in the sysroot, as a relative symlink.
for deb in "$archives"/*.deb; do
  dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./postinst 2>/dev/null || true
done | sed -e ':a' -e '/\\$/{N;s/\\\n//;ba}' | tr -d "\"'" |
  awk '/update-alternatives .*--install/ {
         for (i = 1; i <= NF && $i != "--install"; i++) {}
         prio = $(i + 4); print prio, $(i + 1), $(i + 3)
         for (j = i + 5; j + 3 <= NF; j++) if ($j == "--slave") print prio, $(j + 1), $(j + 3)
       }' |
  grep -v '[$]' | sort -n -k1,1 | while read -r _ link target; do
    if [ -e "$tmp$target" ]; then
      mkdir -p "$tmp$(dirname "$link")"
      ln -sfn "$(realpath -s -m --relative-to="$tmp$(dirname "$link")" "$tmp$target")" "$tmp$link"
    fi
  done

# 2. OpenCV's CMake files from libopencv-dev, trimmed to the modules whose libraries are present:
#    the others leave the file-existence check and OpenCV_LIB_COMPONENTS (asking for one fails).
dpkg-deb --fsys-tarfile "$(ls "$tmp"/var/cache/vilivo/libopencv-dev_*.deb)" |
  tar -x -C "$tmp" "./usr/lib/$TRIPLET/cmake/opencv4"
ocv="$lib/cmake/opencv4"
absent=()
while read -r target file; do
  file="${file//\$\{_IMPORT_PREFIX\}/$tmp/usr}"
  [ -e "$file" ] || absent+=("$target")
done < <(sed -n 's/^list(APPEND _cmake_import_check_files_for_\([a-z0-9_]*\) "\([^"]*\)" )$/\1 \2/p' \
           "$ocv/OpenCVModules-release.cmake")
for t in "${absent[@]}"; do
  sed -i -e "/^list(APPEND _cmake_import_check_targets $t )\$/d" \
         -e "/^list(APPEND _cmake_import_check_files_for_$t /d" "$ocv/OpenCVModules-release.cmake"
  sed -i -e "/^set(OpenCV_LIB_COMPONENTS /{s/;$t;/;/;s/ $t;/ /;s/;$t)/)/}" "$ocv/OpenCVConfig.cmake"
done

# 3. Absolute library paths in CMake export files (Ceres: /usr/lib/<triplet>/liblapack.so, ...),
#    made relative to the file's install prefix, which is <sysroot>/usr when found there.
# shellcheck disable=SC2016  # ${_IMPORT_PREFIX} is CMake's
grep -rlE 'INTERFACE_LINK_LIBRARIES.*[";]/usr/' "$lib/cmake" | while read -r f; do
  if grep -q '_IMPORT_PREFIX' "$f"; then
    sed -i -e '/INTERFACE_LINK_LIBRARIES/{s#"/usr/#"${_IMPORT_PREFIX}/#g;s#;/usr/#;${_IMPORT_PREFIX}/#g}' "$f"
  fi
done

# 4. Absolute symlinks (usr/lib/<triplet>/libz.so -> /lib/<triplet>/libz.so.1.2.13) made relative.
rm -rf "${tmp:?}/dev"
find "$tmp" -type l -lname '/*' -print0 | while IFS= read -r -d '' l; do
  ln -sfn "$(realpath -s -m --relative-to="$(dirname "$l")" "$tmp$(readlink "$l")")" "$l"
done

# 5. What the build does not need.
rm -rf "$archives" "$tmp"/var/cache/vilivo \
       "$tmp"/usr/share/doc "$tmp"/usr/share/man "$tmp"/usr/share/info "$tmp"/usr/share/locale

stamp_text >"$tmp/$STAMP_NAME"
rm -rf "$SYSROOT"
mv "$tmp" "$SYSROOT"
trap - EXIT
echo "install-cross-aarch64: done: $SYSROOT ($(du -sh "$SYSROOT" | cut -f1), $ndebs packages," \
     "${download} MB downloaded, $(( $(date +%s) - start )) s)"
