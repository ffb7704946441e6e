#!/usr/bin/env bash
# The shared libraries `dockbench` loads before its first line (the loader's
# own list, LD_TRACE_LOADED_OBJECTS: deterministic, unlike a time): most of
# the start-up is their loading and relocation (docs/benchmarks.md,
# "Start-up"). No video back-end (videoio, FFmpeg, GStreamer) and no image
# codecs (imgcodecs, GDAL): plugins a run loads when it reads video or
# images; and at most BOUND libraries in all. With VIDEO_PLUGIN, that the
# video reader links no image codecs (imgcodecs, GDAL) and no GStreamer:
# through OpenCV's videoio their pages were 60 of a video run's 100 MB
# resident (docs/benchmarks.md, "Memory").
#   startup_libraries.sh DOCKBENCH BOUND [VIDEO_PLUGIN]
set -euo pipefail
binary="$1" bound="$2"
list=$(LD_TRACE_LOADED_OBJECTS=1 "$binary")
count=$(printf '%s\n' "$list" | grep -c .)
echo "startup: $count shared libraries (bound $bound)"
if printf '%s\n' "$list" | grep -E 'libopencv_videoio|libavcodec|libavformat|libgst|libopencv_imgcodecs|libgdal'; then
  echo "startup: a video back-end or the image codecs are loaded at start-up (above)"
  exit 1
fi
[ "$count" -le "$bound" ] || { echo "startup: more than $bound"; exit 1; }
if [ $# -ge 3 ]; then
  plugin_list=$(ldd "$3")
  echo "startup: the video plugin links $(printf '%s\n' "$plugin_list" | grep -c .) libraries"
  if printf '%s\n' "$plugin_list" | grep -E 'libopencv_videoio|libopencv_imgcodecs|libgdal|libgst'; then
    echo "startup: the video plugin links the image codecs or GStreamer (above)"
    exit 1
  fi
fi
