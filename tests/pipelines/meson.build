# The pipelines/ scripts and the example applications, run as a person
# runs them (gst-launch-1.0, /usr/bin/python3), against the plugin as built
# here: every script that needs no camera and no display, with a test
# source and bounded frames (suite gst), and the click in a real X display
# (Xvfb, ximagesink, xdotool; suite display).  Each test has a registry of
# its own in the build directory and sees only this plugin and the
# system's.  Skips (exit 77) say what is missing.

sh = find_program('sh')

# Under -Db_sanitize=address the plugin needs ASan's runtime loaded first
# in gst-launch-1.0, gst-inspect-1.0 and python3, which are not built with
# it (lib.sh wraps them); what those programs leave at exit is not ours
# (the element tests check leaks).
pipeline_preload = ''
pipeline_asan_options = ''
if get_option('b_sanitize').contains('address')
  pipeline_preload = run_command(cc, '-print-file-name=libasan.so',
    check : true).stdout().strip()
  pipeline_asan_options = 'detect_leaks=0:verify_asan_link_order=0'
endif

# name : [suite, script, arguments]
pipeline_tests = {
  'pipeline-camera-track' : ['gst', 'run-pipeline.sh', ['camera-track']],
  'pipeline-camera-pantilt' : ['gst', 'run-pipeline.sh', ['camera-pantilt']],
  'pipeline-file-track' : ['gst', 'run-pipeline.sh', ['file-track']],
  # a failed run (no video in the input) leaves earlier results as they were
  'pipeline-file-track-failures' : ['gst', 'run-pipeline.sh',
    ['file-track-failures']],
  # warnings and errors reach the terminal and pipeline.log; a property out
  # of its range is an error (scripts/main.sh, pipelines/*.sh)
  'pipeline-messages' : ['gst', 'run-pipeline.sh', ['messages']],
  # --help of every script; main.sh's summary.json against the run's CSVs
  'pipeline-help' : ['gst', 'run-pipeline.sh', ['help']],
  'pipeline-summary' : ['gst', 'run-pipeline.sh', ['summary']],
  'pipeline-rtp' : ['gst', 'run-pipeline.sh', ['rtp']],
  'pipeline-element-examples' : ['gst', 'run-pipeline.sh',
    ['element-examples']],
  # every script is run by one of the above, every doc launch line is in
  # pipelines/
  'pipeline-coverage' : ['gst', 'run-pipeline.sh', ['coverage']],
  'example-track-app' : ['gst', 'run-example.sh',
    ['track-app', track_app_exe.full_path()]],
  'example-track-app-py' : ['gst', 'run-example.sh',
    ['track-app.py', meson.project_source_root() / 'examples' / 'track-app.py',
     track_app_exe.full_path()]],
}
# the clicks on tools/scenegen's car
pipeline_depends = [gst_plugin, track_app_exe]
if have_tools
  pipeline_tests += {
    'click' : ['display', 'click.sh', [scenegen_exe.full_path()]],
  }
  pipeline_depends += scenegen_exe
endif

# Cross-built, the plugin is not for this machine's gst-launch-1.0; nor is
# a sanitized one without a shared ASan runtime to preload (clang's).
if meson.is_cross_build() or (pipeline_preload != '' and
    not pipeline_preload.startswith('/'))
  message('pipeline tests left out: the plugin cannot be loaded by this ' +
    'machine\'s gst-launch-1.0')
  pipeline_tests = {}
endif

foreach name, t : pipeline_tests
  env = environment()
  env.set('GST_PLUGIN_PATH', gst_plugin_build_dir)
  env.set('GST_PLUGIN_SYSTEM_PATH', gst_dep.get_variable('pluginsdir'))
  env.set('GST_REGISTRY', meson.current_build_dir() / 'registry-' + name + '.bin')
  env.set('LT_PIPELINE_TEST_DIR', meson.current_build_dir())
  # scripts/main.sh's LIBTRACK_BUILD: this build (already built)
  env.set('LT_BUILD_DIR', meson.project_build_root())
  if pipeline_preload != ''
    env.set('LT_TEST_PRELOAD', pipeline_preload)
    env.append('ASAN_OPTIONS', pipeline_asan_options, separator : ':')
  endif
  test(name, sh, args : [files(t[1])] + t[2],
    env : env, suite : t[0],
    depends : pipeline_depends,
    timeout : 120)
endforeach
