# Reliability: the pipeline under valgrind's memcheck (suite valgrind), a
# long run with targets coming and going (suite soak: 10,000 frames here,
# SOAK_FRAMES=108000 for the hour; see soak.c), and a thousand state
# changes with flushing seeks and EOS (suite stress).  Each has a registry
# of its own in the build directory and sees only this plugin and the
# system's, as the element tests do.
#
# In a sanitized build the valgrind and soak tests skip (exit 77): valgrind
# cannot run an ASan program, and ASan's quarantine and shadow memory make
# resident memory mean nothing for the soak.  The stress test runs there
# too, with LeakSanitizer checking its thousand starts and stops (and the
# element tests' lsan.supp for what the registry scan of system plugins
# leaves).  Cross-built, the plugin is not for this machine's
# gst-launch-1.0: they are left out.

gstapp_dep = dependency('gstreamer-app-1.0', version : '>= 1.22',
  required : false)

reliability_skip = ''
if get_option('b_sanitize') != 'none'
  reliability_skip = 'sanitized build (b_sanitize=' + \
    get_option('b_sanitize') + '): valgrind and RSS checks need a plain one'
endif

# name : [suite, timeout, program, arguments, runs in a sanitized build]
reliability_tests = {
  'valgrind-pipeline' : ['valgrind', 600, find_program('sh'),
    [files('valgrind-pipeline.sh'), meson.current_build_dir() / 'valgrind'],
    false],
  'stress-states' : ['stress', 600,
    executable('test-stress', 'stress.c', 'procstat.c', dependencies : [gst_dep]),
    [meson.current_build_dir()], true],
}
if gstapp_dep.found()
  reliability_tests += {
    'soak' : ['soak', 900,
      executable('test-soak', 'soak.c', 'procstat.c', dependencies : [gst_dep, gstapp_dep]),
      [meson.current_build_dir() / 'soak-tracks.txt'], false],
  }
endif

if not meson.is_cross_build()
  foreach name, t : reliability_tests
    env = environment({
      'GST_PLUGIN_PATH' : gst_plugin_build_dir,
      'GST_PLUGIN_SYSTEM_PATH' : gst_dep.get_variable('pluginsdir'),
      'GST_REGISTRY' : meson.current_build_dir() / 'registry-' + name + '.bin',
      'LT_RELIABILITY_SKIP' : t[4] ? '' : reliability_skip,
    })
    if t[4]
      # As the element tests: scanning in this process (an ASan-built
      # plugin cannot be loaded by the uninstrumented gst-plugin-scanner).
      # Not for gst-launch-1.0 under valgrind: its registry is made first,
      # outside valgrind, by the fork of the scanner.
      env.set('GST_REGISTRY_FORK', 'no')
      env.set('LSAN_OPTIONS', 'suppressions=' +
        meson.current_source_dir() / '..' / 'gst' / 'lsan.supp')
      env.append('ASAN_OPTIONS', 'fast_unwind_on_malloc=0', separator : ':')
    endif
    test(name, t[2], args : t[3], env : env, suite : t[0],
      depends : gst_plugin, timeout : t[1])
  endforeach
endif

# Races (suite tsan): the pipeline streams while other threads set
# properties, emit the action signals and click (tsan.c).  In a
# -Db_sanitize=thread build (scripts/test.sh makes one) tsan-glib.c makes
# the GMutex and GCond calls of our plugin visible to ThreadSanitizer, and
# any report ends the run with exit code 66.  No suppressions:
# ignore_noninstrumented_modules stops TSan's interceptors (malloc, free,
# memcpy, ...) from reporting for the uninstrumented GLib and GStreamer,
# whose own loads and stores it does not see anyway; every report left
# has a frame in code built here.  In other builds it is a plain
# concurrency test.  Only this plugin is scanned; the test loads the two
# system plugins it needs.
if not meson.is_cross_build()
  tsan_sources = ['tsan.c']
  tsan_env = environment({
    'GST_PLUGIN_PATH' : gst_plugin_build_dir,
    'GST_PLUGIN_SYSTEM_PATH' : '',
    'GST_REGISTRY' : meson.current_build_dir() / 'registry-tsan.bin',
    'GST_REGISTRY_FORK' : 'no',
    'LSAN_OPTIONS' : 'suppressions=' +
      meson.current_source_dir() / '..' / 'gst' / 'lsan.supp',
  })
  if get_option('b_sanitize').contains('thread')
    tsan_sources += ['tsan-glib.c']
    tsan_env.set('TSAN_OPTIONS', ':'.join([
      'halt_on_error=1', 'exitcode=66', 'second_deadlock_stack=1',
      'ignore_noninstrumented_modules=1']))
  endif
  tsan_env.append('ASAN_OPTIONS', 'fast_unwind_on_malloc=0', separator : ':')
  test('tsan-pipeline', executable('test-tsan', tsan_sources,
      dependencies : [gst_dep, gstvideo_dep, cc.find_library('dl')],
      export_dynamic : true),
    args : [gst_dep.get_variable('pluginsdir')],
    env : tsan_env, suite : 'tsan', depends : gst_plugin, timeout : 120)
endif
