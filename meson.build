project('libtrack', 'c',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 1.0.0',
  default_options : [
    'c_std=gnu11',
    'cpp_std=c++17',
    'warning_level=2',
    'buildtype=debugoptimized',
  ])

cc = meson.get_compiler('c')
have_cpp = add_languages('cpp', native : false, required : false)

warning_flags = cc.get_supported_arguments([
  '-Wshadow',
  '-Wpointer-arith',
  '-Wmissing-prototypes',
  '-Wstrict-prototypes',
  '-Wold-style-definition',
  '-Wdeclaration-after-statement',
  '-Wformat=2',
  '-Wformat-security',
  '-Wundef',
  '-Wcast-align',
  '-Wwrite-strings',
  '-Wvla',
  '-Wnull-dereference',
  '-Wdouble-promotion',
  '-Wimplicit-fallthrough',
])
add_project_arguments(warning_flags, language : 'c')

m_dep = cc.find_library('m', required : false)
threads_dep = dependency('threads')

host_cpu = host_machine.cpu_family()

subdir('libtrack')
# libtrack-servo: the servo controllers (termios, libusb), a library of
# its own so that libtrack does no device I/O.
subdir('libtrack-servo')

# OpenCV is an independent oracle in tests and a peer in benchmarks, never
# a dependency of libtrack; its dnn module runs vehicledetect's net in a
# library of its own (dnn/: libtrack-dnn), which the plugin links.
if have_cpp
  opencv_dep = dependency('opencv4', required : get_option('opencv'))
else
  opencv_dep = dependency('', required : false)
endif
subdir('dnn')

# The GStreamer plugin (gst-plugin/), optional: -Dgst=enabled|disabled|auto.
gst_opt = get_option('gst')
gst_dep = dependency('gstreamer-1.0', version : '>= 1.22', required : gst_opt)
gstbase_dep = dependency('gstreamer-base-1.0', version : '>= 1.22',
  required : gst_opt)
gstvideo_dep = dependency('gstreamer-video-1.0', version : '>= 1.22',
  required : gst_opt)
gst_found = gst_dep.found() and gstbase_dep.found() and gstvideo_dep.found()
gstcheck_dep = dependency('', required : false)
if gst_found
  # The element tests' GstHarness.
  gstcheck_dep = dependency('gstreamer-check-1.0', version : '>= 1.22',
    required : false)
  subdir('gst-plugin')
endif

cmocka_dep = dependency('cmocka', required : get_option('tests'))

# The test fixtures and offline tools (tools/: scenegen, evaluate, hover,
# experiments), and the benchmarks (bench/, which build on tools/).
have_tools = get_option('tools').allowed()
if have_tools
  subdir('tools')
elif cmocka_dep.found()
  message('-Dtools=disabled: the tests and the example that use tools/ ' +
    '(scenegen, eval, hover, tracker, associate, click) are left out')
endif
if get_option('bench').allowed()
  subdir('bench')
endif
subdir('examples')
if get_option('fuzz').enabled()
  subdir('fuzz')
endif
if cmocka_dep.found()
  subdir('tests')
endif

summary({
  'SIMD kernels' : simd_summary,
  'OpenCV oracle / peer' : opencv_dep.found(),
  'OpenCV DNN (vehicledetect)' : lt_dnn_dep.found(),
  'tests' : cmocka_dep.found(),
  'tools (fixtures, scenegen, evaluate)' : have_tools,
  'benchmarks' : get_option('bench').allowed(),
  'GStreamer plugin' : gst_found,
}, section : 'libtrack')
