# Tests, all cmocka, all run by `meson test`.  Suites: unit (each module),
# simd (every kernel set against the C reference), oracle (OpenCV as an
# independent oracle), api (the public headers alone, from C99 and C++).

lt_test_lib = static_library('lt-test', 'lt-test.c')
test_deps = [libtrack_internal_dep, cmocka_dep, m_dep]

# name : [sources, suite]
c_tests = {
  # common views, errors, grey conversion
  'common' : [files('test-common.c'), 'unit'],
  # SAD search driver, dispatcher, arg-min and tie rule
  'sad' : [files('test-sad.c'), 'unit'],
  # every SIMD SAD kernel against the C reference
  'sad-simd' : [files('test-sad-simd.c'), 'simd'],
  # the kernel table: every set's entries and fallbacks, the active one
  'kernels' : [files('test-kernels.c'), 'unit'],
  # template update
  'template' : [files('test-template.c'), 'unit'],
  # boxes and the gated assignment
  'assign' : [files('test-assign.c'), 'unit'],
  # extraction: saturation, mask, morphology, labelling, size filter
  'extract' : [files('test-extract.c'), 'unit'],
  'extract-simd' : [files('test-extract-simd.c'), 'simd'],
  # luma of RGB rows, every kernel set against C
  'luma-simd' : [files('test-luma-simd.c'), 'simd'],
  # pan-tilt law and traffic measures
  'pantilt' : [files('test-pantilt.c'), 'unit'],
  'traffic' : [files('test-traffic.c'), 'unit'],
  # the targets list and the rule that makes vehicles new targets
  'targets' : [files('test-targets.c'), 'unit'],
  # the detector's plain-C half: decoding, NMS, letterbox, tiles
  'detect' : [files('test-detect.c'), 'unit'],
  # polygon regions of interest: text form, point in region
  'roi' : [files('test-roi.c'), 'unit'],
  # servo protocols: encoders, device strings, serial backends through a
  # pty byte for byte, reconnection, dry run and log
  'servo' : [files('test-servo.c'), 'unit'],
}

# name : extra dependencies
c_test_deps = {
  'servo' : [libtrack_servo_internal_dep],
}

foreach name, t : c_tests
  exe = executable('test-' + name, t[0],
    link_with : lt_test_lib,
    dependencies : c_test_deps.get(name, []) + test_deps)
  test(name, exe, suite : t[1], timeout : 300)
endforeach

if have_tools
  # The multi-target tracker, and tracking by detection, on tools/synth.c's
  # frames.
  synth_tests = {
    'tracker' : [files('test-tracker.c'), 'unit'],
    'associate' : [files('test-associate.c'), 'unit'],
  }
  foreach name, t : synth_tests
    exe = executable('test-' + name, t[0],
      include_directories : tools_inc,
      link_with : [lt_test_lib, synth_lib],
      dependencies : test_deps)
    test(name, exe, suite : t[1], timeout : 300)
  endforeach

  # The synthetic aerial scene (tools/scene.c) and its CLI, tools/scenegen.
  test('scenegen', executable('test-scenegen', 'test-scenegen.c',
      include_directories : tools_inc,
      link_with : scene_lib,
      dependencies : [libtrack_dep, cmocka_dep, m_dep]),
    # A cross build's scenegen cannot be spawned here: its CLI test skips.
    args : meson.is_cross_build() ? [] : [scenegen_exe],
    suite : 'unit', timeout : 300)

  # The evaluation measures (tools/eval-measure.c).
  test('eval', executable('test-eval', 'test-eval.c',
      include_directories : tools_inc,
      link_with : eval_lib,
      dependencies : [cmocka_dep, m_dep]),
    # A cross build's evaluate cannot be spawned here: its CLI test skips.
    args : meson.is_cross_build() ? [] : [evaluate_exe],
    suite : 'unit')

  # tools/hover's geometry (tools/hover-geom.c), and its CLI on a photograph
  # that the test draws (a PNG: libpng), when it is built and can run here.
  test('hover', executable('test-hover', 'test-hover.c',
      include_directories : tools_inc,
      c_args : hover_cli.length() > 0 ? ['-DTEST_HOVER_CLI'] : [],
      link_with : hover_lib,
      dependencies : [cmocka_dep, m_dep] +
        (hover_cli.length() > 0 ? [hover_png_dep] : [])),
    args : meson.is_cross_build() ? [] : hover_cli,
    suite : 'unit')
endif

# The Maestro's USB backend through the real libusb, against Maestros that
# umockdev emulates in the test's process.  umockdev-wrapper preloads
# libumockdev-preload, which comes before ASan's runtime in the library
# order; ASan is told that this is fine.
umockdev_dep = dependency('umockdev-1.0', required : false)
umockdev_wrapper = find_program('umockdev-wrapper', required : false)
if usb_dep.found() and umockdev_dep.found() and umockdev_wrapper.found()
  servo_usb_env = environment()
  servo_usb_env.append('ASAN_OPTIONS', 'verify_asan_link_order=0',
    separator : ':')
  test('servo-usb', umockdev_wrapper,
    args : [executable('test-servo-usb', 'test-servo-usb.c', 'maestro-emu.c',
      dependencies : [libtrack_servo_internal_dep] + test_deps +
        [usb_dep, umockdev_dep])],
    env : servo_usb_env, suite : 'unit', timeout : 120)
endif

# LIBTRACK_SIMD, read on first use: one process per value (set by the test
# itself before its first libtrack call), so each choice is made afresh.
sad_env_exe = executable('test-sad-env', 'test-sad-env.c',
  link_with : lt_test_lib,
  dependencies : test_deps)
foreach name, value : {'c' : 'c', 'sse2' : 'sse2', 'avx2' : 'avx2',
    'avx512' : 'avx512', 'neon' : 'neon', 'auto' : 'auto', 'empty' : '',
    'unset' : '--unset', 'bad' : 'AVX2'}
  test('sad-env-' + name, sad_env_exe, args : [value], suite : 'unit')
endforeach

# The public headers alone (libtrack's and libtrack-servo's): C99
# pedantic, and C++.
test('headers-c99', executable('test-headers-c99', 'test-headers.c',
    c_args : ['-std=c99', '-pedantic', '-Werror', '-Wall', '-Wextra'],
    dependencies : [libtrack_dep, libtrack_servo_dep, cmocka_dep]),
  suite : 'api')
if have_cpp
  test('headers-cpp', executable('test-headers-cpp', 'test-headers-cpp.cpp',
      cpp_args : ['-pedantic', '-Werror', '-Wall', '-Wextra'],
      dependencies : [libtrack_dep, libtrack_servo_dep, cmocka_dep]),
    suite : 'api')
endif

# libtrack-dnn's C API, compiled as C99 -pedantic.
if lt_dnn_dep.found()
  test('dnn', executable('test-dnn', 'test-dnn.c',
      c_args : ['-std=c99', '-pedantic', '-Werror', '-Wall', '-Wextra'],
      dependencies : [lt_dnn_dep, cmocka_dep]),
    suite : 'api')
endif

if opencv_dep.found()
  cpp_tests = {
    'sad-opencv' : files('test-sad-opencv.cpp'),
    'extract-opencv' : files('test-extract-opencv.cpp'),
    # lt_detect_nms against cv::dnn::NMSBoxes
    'detect-opencv' : files('test-detect-opencv.cpp'),
  }
  foreach name, src : cpp_tests
    exe = executable('test-' + name, src,
      link_with : lt_test_lib,
      dependencies : test_deps + [opencv_dep])
    test(name, exe, suite : 'oracle', timeout : 300)
  endforeach
endif

# The project's model in OpenCV 4.6's ONNX importer (Debian's python3-opencv,
# the same OpenCV as the element's): it loads, and its output equals
# PyTorch's at export within 1e-4 on fixed inputs (train/check-onnx.py with
# models/vehicles-check.npz).
debian_python = find_program('/usr/bin/python3', required : false)
if debian_python.found() and not meson.is_cross_build() and run_command(
    debian_python, '-c', 'import cv2, numpy', check : false).returncode() == 0
  test('model-onnx', debian_python,
    args : [meson.project_source_root() / 'train' / 'check-onnx.py',
      meson.project_source_root() / 'models' / 'vehicles.onnx'],
    suite : 'oracle', timeout : 120)
endif

# The scripts' install lists and file helpers.
subdir('scripts')

# The GStreamer elements, through GstHarness; the pipelines/ scripts and
# the example applications, as a person runs them.
if gst_found and gstcheck_dep.found()
  subdir('gst')
  subdir('pipelines')
  subdir('reliability')
endif
