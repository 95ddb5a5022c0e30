# The GStreamer plugin (libgstlibtrack.so): glue around libtrack, one file
# per element.  Adding an element is one line here (its source) and one in
# plugin.c (LIBTRACK_ELEMENTS).

gst_plugin_sources = files(
  'plugin.c',
  'gstltmeta.c',
  'gstltdraw.c',
  'gstltfile.c',
  'gstvehicleextract.c',
  'gsttemplatetrack.c',
  'gstpantiltsink.c',
)
gst_plugin_deps = [libtrack_dep, gst_dep, gstbase_dep, gstvideo_dep, m_dep]

gst_plugin_dir = get_option('libdir') / 'gstreamer-1.0'
gst_plugin = shared_module('gstlibtrack', gst_plugin_sources,
  c_args : [
    '-DVERSION="@0@"'.format(meson.project_version()),
    '-DPACKAGE="libtrack"',
    '-DPACKAGE_NAME="libtrack"',
    '-DPACKAGE_ORIGIN="Unknown package origin"',
  ],
  dependencies : gst_plugin_deps,
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : gst_plugin_dir)
# Where tests and the pipelines/ scripts find the built plugin.
gst_plugin_build_dir = meson.current_build_dir()
