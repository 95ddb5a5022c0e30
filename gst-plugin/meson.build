# The GStreamer plugin (libgstlibtrack.so): glue around libtrack, one file
# per element.  Adding an element is one line here (its source) and one in
# plugin.c (LIBTRACK_ELEMENTS).

gst_plugin_sources = files(
  'plugin.c',
  'gstltmeta.c',
  'gstltdraw.c',
  'gstltfile.c',
  'gstltoutput.c',
  'gstltroi.c',
  'gstvehicleextract.c',
  'gsttemplatetrack.c',
  'gstpantiltsink.c',
)
gst_plugin_deps = [libtrack_dep, libtrack_servo_dep, gst_dep, gstbase_dep,
  gstvideo_dep, m_dep]
gst_plugin_c_args = []

# vehicledetect needs libtrack-dnn (OpenCV's dnn module): without it the
# plugin is built without that element.  The project's model is installed
# into DATADIR/libtrack and, in the build tree, copied beside the built
# plugin, where the element looks first.
fs = import('fs')
lt_model_dir = get_option('prefix') / get_option('datadir') / 'libtrack'
if lt_dnn_dep.found()
  gst_plugin_sources += files('gstvehicledetect.c')
  gst_plugin_deps += lt_dnn_dep
  gst_plugin_c_args += ['-DLT_HAVE_DNN=1',
    '-DLT_MODEL_DIR="@0@"'.format(lt_model_dir)]
  foreach f : ['vehicles.onnx', 'vehicles.json']
    model_file = meson.project_source_root() / 'models' / f
    if fs.is_file(model_file)
      configure_file(input : model_file, output : f, copy : true)
      install_data(model_file, install_dir : lt_model_dir)
    endif
  endforeach
endif

# trackpublish needs libmosquitto (libmosquitto-dev) and json-glib
# (libjson-glib-dev); without them the plugin has no trackpublish.
mosquitto_dep = dependency('libmosquitto', required : false)
jsonglib_dep = dependency('json-glib-1.0', required : false)
have_trackpublish = mosquitto_dep.found() and jsonglib_dep.found()
if have_trackpublish
  gst_plugin_sources += files('gsttrackpublish.c')
  gst_plugin_deps += [mosquitto_dep, jsonglib_dep]
  gst_plugin_c_args += ['-DLT_HAVE_TRACKPUBLISH=1']
endif

gst_plugin_dir = get_option('libdir') / 'gstreamer-1.0'
gst_plugin = shared_module('gstlibtrack', gst_plugin_sources,
  c_args : [
    '-DVERSION="@0@"'.format(meson.project_version()),
    '-DPACKAGE="libtrack"',
    '-DPACKAGE_NAME="libtrack"',
    '-DPACKAGE_ORIGIN="Unknown package origin"',
  ] + gst_plugin_c_args,
  dependencies : gst_plugin_deps,
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : gst_plugin_dir)
# Where tests and the pipelines/ scripts find the built plugin.
gst_plugin_build_dir = meson.current_build_dir()
