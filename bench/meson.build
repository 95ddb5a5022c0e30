# Benchmarks: not tests.  Each prints its figures side by side with its
# OpenCV peer measured in the same run, as ratios.  bench/run builds and runs
# them all.
# Deterministic test frames, for the tests and examples as well.
synth_lib = static_library('lt-synth', 'synth.c')
synth_inc = include_directories('.')

# The synthetic aerial traffic scene and its CLI (bench/scenegen): plain C
# and libm, no libtrack, no OpenCV, built always (the main job's input
# clip, the tests, the evaluation).  No contracted multiply-adds, so the
# bytes do not depend on the target's FMA.
scene_lib = static_library('lt-scene', 'scene.c',
  c_args : cc.get_supported_arguments(['-ffp-contract=off']),
  dependencies : m_dep)
scenegen_exe = executable('scenegen', 'scenegen.c',
  link_with : scene_lib,
  dependencies : m_dep)

# Tracks against ground truth (bench/evaluate; the measures in eval.c, which
# the tests call directly): plain C and libm, built always.
eval_lib = static_library('lt-eval', 'eval.c', dependencies : m_dep)
evaluate_exe = executable('evaluate', 'evaluate.c',
  link_with : eval_lib,
  dependencies : m_dep)

# A hovering camera over a labelled aerial photograph (bench/hover): the
# geometry in plain C and libm (tests/test-hover.c), the CLI with libpng
# and libjpeg (scripts/deps.sh bench), built when both are found.
hover_lib = static_library('lt-hover', 'hover-geom.c', dependencies : m_dep)
hover_png_dep = dependency('libpng', required : false)
hover_jpeg_dep = dependency('libjpeg', required : false)
hover_cli = []
if hover_png_dep.found() and hover_jpeg_dep.found()
  hover_cli = [executable('hover', 'hover.c',
    link_with : hover_lib,
    dependencies : [hover_png_dep, hover_jpeg_dep, m_dep])]
endif

# The paper's experiments (figure 7's alpha sweep, the camera-motion and
# occlusion limits) on scene.c's clips, with libtrack: built always, no
# OpenCV; bench/plot.py draws the PNGs.
experiments_exe = executable('experiments', 'experiments.c',
  c_args : ['-DEXP_PLOT_SCRIPT="@0@"'.format(
    meson.current_source_dir() / 'plot.py')],
  link_with : [scene_lib, eval_lib],
  dependencies : [libtrack_dep, m_dep])

if opencv_dep.found() and get_option('bench').allowed()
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
if gst_found and bench_gstapp_dep.found() and get_option('bench').allowed()
  executable('bench-pipeline', 'bench-pipeline.c', 'bench-common.c',
    c_args : ['-DBENCH_GST', '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-bench-pipeline.bin')],
    link_with : scene_lib,
    dependencies : [gst_dep, bench_gstapp_dep, gstvideo_dep, m_dep])
endif

# --- bench-peers (bench/peers.sh) -----------------------------------------
# templatetrack against GStreamer's own OpenCV trackers (cvtracker,
# templatematch) on the same input, each pipeline timed against a
# decode-only baseline and its boxes written as MOTChallenge tracks for
# bench/evaluate: C with GStreamer; the OpenCV elements are Debian's
# gstreamer1.0-opencv plugin, found at run time, not linked.
if gst_found and get_option('bench').allowed()
  executable('bench-peers', 'bench-peers.c',
    dependencies : [gst_dep, gstvideo_dep])
endif
# --- end of bench-peers ----------------------------------------------------

# The detections that reach a point of a pipeline, per frame, for the peer
# multi-target tracker (bench/mot-peers.sh): C with GStreamer.
if gst_found and get_option('bench').allowed()
  executable('mot-detections', 'mot-detections.c',
    dependencies : [gst_dep, gstvideo_dep])
endif

# The paper's figure 13 (bench/fig13.c): vehicles in view, estimated by
# vehicleextract ! templatetrack mode=auto against the truth, and the two
# elements' time per frame; bench/plot.py draws the PNGs.
if gst_found and bench_gstapp_dep.found() and get_option('bench').allowed()
  executable('fig13', 'fig13.c', 'bench-common.c',
    c_args : ['-DBENCH_GST',
      '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-fig13.bin'),
      '-DFIG13_PLOT_SCRIPT="@0@"'.format(
        meson.current_source_dir() / 'plot.py')],
    link_with : [scene_lib, eval_lib],
    dependencies : [gst_dep, bench_gstapp_dep, m_dep])
endif

# The learned detector beside the paper's extraction (bench/detect-eval.cpp):
# accuracy on the held-out real images and cost on one core, through
# libtrack-dnn and in GStreamer pipelines; built with libtrack-dnn.
if (lt_dnn_dep.found() and gst_found and bench_gstapp_dep.found() and
    get_option('bench').allowed())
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
if gst_found and get_option('bench').allowed() and is_variable('have_trackpublish') and have_trackpublish
  executable('bench-mqtt', 'bench-mqtt.c', 'bench-common.c',
    c_args : ['-DBENCH_GST',
      '-DBENCH_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DBENCH_REGISTRY="@0@"'.format(
        meson.current_build_dir() / 'registry-bench-mqtt.bin')],
    dependencies : [gst_dep, bench_gstapp_dep, gstvideo_dep, mosquitto_dep, m_dep])
endif
