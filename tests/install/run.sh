#!/usr/bin/env bash
# Installs the build tree into a fresh prefix and builds a program outside the
# tree against it twice: through find_package(dockbench CONFIG) and through
# pkg-config. Each build runs and checks its answers (consumer/consumer.cpp).
#   run.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build="$1" src="$2" work="$3"
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
test -x "$prefix/bin/dockbench" || { echo "install: no bin/dockbench"; exit 1; }
"$prefix/bin/dockbench" --help > /dev/null
# --video's reader is a plugin the installed dockbench finds in its prefix:
# a file that is no video gets the reader's answer, not "cannot be loaded".
for plugin in libdockbench_video.so libdockbench_codecs.so; do
  test -f "$prefix/lib/dockbench/$plugin" || { echo "install: no lib/dockbench/$plugin"; exit 1; }
done
video_error=$(env -u DOCKBENCH_PLUGIN_DIR "$prefix/bin/dockbench" pose \
  --camera "$src/fixtures/cameras/synthetic_1280x960.yaml" \
  --layout "$src/fixtures/layouts/paper_ring8.yaml" --video "$src/README.md" -o - 2>&1 || true)
case "$video_error" in
  *"cannot open as a video"*) ;;
  *) echo "install: --video: $video_error"; exit 1 ;;
esac
# And images: a JPEG (read by io itself) and a PGM (through the installed
# codecs plugin); decoded, each is found to be another camera's size.
pgm="$work/gray.pgm"
{ printf 'P5\n640 480\n255\n'; head -c 307200 /dev/zero; } > "$pgm"
for image in "$src/fixtures/calib/opencv-left/left01.jpg" "$pgm"; do
  image_error=$(env -u DOCKBENCH_PLUGIN_DIR "$prefix/bin/dockbench" pose \
    --camera "$src/fixtures/cameras/synthetic_1280x960.yaml" \
    --layout "$src/fixtures/layouts/paper_ring8.yaml" --image "$image" -o - 2>&1 || true)
  case "$image_error" in
    *"the image is 640 x 480 px"*) ;;
    *) echo "install: --image $image: $image_error"; exit 1 ;;
  esac
done

# CMake package. Only the installed prefix is searched: nothing of the build
# tree or the sources can leak in.
cmake -S "$src/tests/install/consumer" -B "$work/cmake-build" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > "$work/cmake-configure.log" 2>&1 ||
  { cat "$work/cmake-configure.log"; exit 1; }
cmake --build "$work/cmake-build" > "$work/cmake-build.log" 2>&1 ||
  { tail -n 40 "$work/cmake-build.log"; exit 1; }
"$work/cmake-build/consumer" "$src/fixtures"

# pkg-config, relocated with the prefix.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pkg-config --exists dockbench
# shellcheck disable=SC2046
c++ -std=c++17 -O1 "$src/tests/install/consumer/consumer.cpp" -o "$work/consumer-pc" \
  $(pkg-config --cflags --libs dockbench) > "$work/pkg-config-build.log" 2>&1 ||
  { tail -n 40 "$work/pkg-config-build.log"; exit 1; }
"$work/consumer-pc" "$src/fixtures"

# The Python module, when the build has one: importable from the prefix's
# site-packages with its type stubs beside it.
if ls "$build"/python/dockbench*.so > /dev/null 2>&1; then
  site=$(ls -d "$prefix"/lib/python3*/dist-packages)
  python=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
  test -f "$site/dockbench.pyi" || { echo "install: no dockbench.pyi in $site"; exit 1; }
  (cd "$work" && PYTHONPATH="$site" "$python" -c "
import dockbench, sys
camera = dockbench.Camera.load(sys.argv[1] + '/cameras/synthetic_1280x960.yaml')
assert camera.width_px == 1280, camera
assert dockbench.__file__.startswith('$site'), dockbench.__file__
for name in (sys.argv[1] + '/calib/opencv-left/left01.jpg', '$pgm'):
    image = dockbench.read_image(name)  # the PGM through the installed plugin
    assert image.shape[:2] == (480, 640), (name, image.shape)
print('consumer: python module from', dockbench.__file__)" "$src/fixtures")
fi
