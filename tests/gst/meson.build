# Element tests: cmocka with GstHarness, against the plugin as built here.
# Each test has a registry of its own in the build directory and sees only
# this plugin and the system's, so neither the user's registry nor an
# installed copy of libtrack's plugin takes part.
gst_test_lib = static_library('lt-gst-test', 'gst-test.c',
  dependencies : [gst_dep, gstvideo_dep, gstcheck_dep, cmocka_dep])
gst_test_deps = [libtrack_dep, libtrack_servo_dep, gst_dep, gstbase_dep,
  gstvideo_dep, gstcheck_dep, cmocka_dep, m_dep]
# pantiltsink's two tests share its sink in a harness (pantiltsink-sink.c).
# pantiltsink-usb drives Pololu Maestros that umockdev emulates, under
# umockdev-wrapper, as tests/meson.build runs servo-usb (libumockdev-preload
# then comes before ASan's runtime).
gst_test_names = ['vehicleextract', 'templatetrack', 'lines', 'pantiltsink',
  'badinput']
gst_test_sources = { 'pantiltsink' : files('pantiltsink-sink.c') }
gst_test_usb = []
if usb_dep.found() and umockdev_dep.found() and umockdev_wrapper.found()
  gst_test_names += 'pantiltsink-usb'
  gst_test_sources += { 'pantiltsink-usb' :
    files('pantiltsink-sink.c', '../maestro-emu.c') }
  gst_test_usb += 'pantiltsink-usb'
endif

# vehicledetect's test, where libtrack-dnn is built: it runs libtrack-dnn
# directly too, and makes its ONNX nets with Debian's python3-onnx (the
# system Python: /usr/bin/python3).
gst_test_extra_deps = {}
gst_test_extra_args = {}
if lt_dnn_dep.found()
  gst_test_names += 'vehicledetect'
  gst_test_extra_deps += { 'vehicledetect' : [lt_dnn_dep] }
  system_python = find_program('/usr/bin/python3', 'python3', required : false)
  gst_test_extra_args += { 'vehicledetect' : [
    '-DLT_PYTHON="@0@"'.format(system_python.found() ?
      system_python.full_path() : 'python3'),
    '-DLT_MAKE_MODELS="@0@"'.format(meson.current_source_dir() / 'make-models.py'),
    '-DLT_SOURCE_DIR="@0@"'.format(meson.project_source_root()),
  ] }
endif

# trackpublish's test starts a real broker (Debian's mosquitto).
mosquitto_prog = find_program('mosquitto', dirs : ['/usr/sbin'],
  required : false)
if have_trackpublish and mosquitto_prog.found()
  gst_test_names += ['trackpublish']
  gst_test_extra_deps += { 'trackpublish' : [mosquitto_dep, jsonglib_dep] }
endif
foreach name : gst_test_names
  usb = name in gst_test_usb
  env = environment()
  env.set('GST_PLUGIN_PATH', gst_plugin_build_dir)
  env.set('GST_PLUGIN_SYSTEM_PATH', gst_dep.get_variable('pluginsdir'))
  env.set('GST_REGISTRY', meson.current_build_dir() / 'registry-' + name + '.bin')
  # Scanning in this process: an ASan-built plugin cannot be loaded by the
  # uninstrumented gst-plugin-scanner.
  env.set('GST_REGISTRY_FORK', 'no')
  # Under -Db_sanitize: what the registry scan of system plugins leaves is
  # not ours (lsan.supp); the full unwinder lets LSan see where it was.
  env.set('LSAN_OPTIONS', 'suppressions=' + meson.current_source_dir() / 'lsan.supp')
  env.append('ASAN_OPTIONS', 'fast_unwind_on_malloc=0', separator : ':')
  # Files the tests write and read back.
  env.set('LT_GST_TEST_DIR', meson.current_build_dir())
  if usb
    env.append('ASAN_OPTIONS', 'verify_asan_link_order=0', separator : ':')
  endif
  exe = executable('test-' + name, 'test-' + name + '.c',
    gst_test_sources.get(name, []),
    link_with : gst_test_lib,
    c_args : gst_test_extra_args.get(name, []),
    dependencies : gst_test_deps + (usb ? [usb_dep, umockdev_dep] : []) +
      gst_test_extra_deps.get(name, []))
  if usb
    test(name, umockdev_wrapper, args : [exe],
      suite : 'gst', env : env, depends : gst_plugin, timeout : 300)
  else
    test(name, exe, suite : 'gst', env : env, depends : gst_plugin,
      timeout : 300)
  endif
endforeach
