# Benchmarks: not tests.  Each prints its figures side by side with its
# OpenCV peer measured in the same run, as ratios.  bench/run builds and runs
# them all.
# Built only with -Dbench=enabled|auto (the root meson.build enters this
# folder only then); the programs that render scenes or score tracks also
# need tools/ (-Dtools).
if opencv_dep.found()
  bench_common = static_library('bench-common', 'bench-common.c',
    include_directories : lt_inc)
  foreach name : ['bench-sad', 'bench-extract']
    executable(name, name + '.cpp',
      link_with : bench_common,
      dependencies : [libtrack_internal_dep, opencv_dep])
  endforeach
endif

# The whole pipeline's frames per second and peak memory on one core
# (bench/bench-pipeline.c): C with GStreamer, built when it is found.
bench_gstapp_dep = dependency('gstreamer-app-1.0', version : '>= 1.22',
  required : false)
if gst_found and bench_gstapp_dep.found() and have_tools
  executable('bench-pipeline', 'bench-pipeline.c', 'bench-common.c',
    c_args : ['-DBENCH_GST', '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-bench-pipeline.bin')],
    include_directories : tools_inc,
    link_with : scene_lib,
    dependencies : [gst_dep, bench_gstapp_dep, gstvideo_dep, libtrack_dep,
      m_dep])
endif

# --- bench-peers (bench/peers.sh) -----------------------------------------
# templatetrack against GStreamer's own OpenCV trackers (cvtracker,
# templatematch) on the same input, each pipeline timed against a
# decode-only baseline and its boxes written as MOTChallenge tracks for
# tools/evaluate: C with GStreamer; the OpenCV elements are Debian's
# gstreamer1.0-opencv plugin, found at run time, not linked.
if gst_found
  executable('bench-peers', 'bench-peers.c',
    dependencies : [gst_dep, gstvideo_dep])
endif
# --- end of bench-peers ----------------------------------------------------

# The detections that reach a point of a pipeline, per frame, for the peer
# multi-target tracker (bench/mot-peers.sh): C with GStreamer.
if gst_found
  executable('mot-detections', 'mot-detections.c',
    dependencies : [gst_dep, gstvideo_dep])
endif

# The paper's figure 13 (bench/fig13.c): vehicles in view, estimated by
# vehicleextract ! templatetrack mode=auto against the truth, and the two
# elements' time per frame; tools/plot.py draws the PNGs.
if gst_found and bench_gstapp_dep.found() and have_tools
  executable('fig13', 'fig13.c', 'bench-common.c',
    c_args : ['-DBENCH_GST',
      '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-fig13.bin'),
      '-DFIG13_PLOT_SCRIPT="@0@"'.format(
        tools_plot_script)],
    include_directories : tools_inc,
    link_with : [scene_lib, eval_lib],
    dependencies : [gst_dep, bench_gstapp_dep, m_dep])
endif

# The learned detector beside the paper's extraction (bench/detect-eval.cpp):
# accuracy on the held-out real images and cost on one core, through
# libtrack-dnn and in GStreamer pipelines; built with libtrack-dnn.
if lt_dnn_dep.found() and gst_found and bench_gstapp_dep.found()
  detect_eval_gst_args = ['-DBENCH_GST',
    '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
    '-DBENCH_REGISTRY="@0@"'.format(
      meson.current_build_dir() / 'registry-detect-eval.bin')]
  executable('detect-eval', 'detect-eval.cpp', 'bench-common.c',
    c_args : detect_eval_gst_args,
    cpp_args : detect_eval_gst_args + [
      '-DLT_SOURCE_DIR="@0@"'.format(meson.project_source_root())],
    dependencies : [lt_dnn_dep, gst_dep, bench_gstapp_dep, opencv_dep,
      m_dep])
endif

# trackpublish's cost per message and a local broker's messages a second
# from 1, 8, 32 pipelines (bench/bench-mqtt.c, run by bench/mqtt.sh with a
# mosquitto of its own): built where trackpublish is.
if gst_found and is_variable('have_trackpublish') and have_trackpublish
  executable('bench-mqtt', 'bench-mqtt.c', 'bench-common.c',
    c_args : ['-DBENCH_GST',
      '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-bench-mqtt.bin')],
    dependencies : [gst_dep, bench_gstapp_dep, gstvideo_dep, mosquitto_dep, m_dep])
endif
