if have_tools
  executable('track-synthetic', 'track-synthetic.c',
    include_directories : tools_inc,
    link_with : synth_lib,
    dependencies : [libtrack_dep, m_dep])
endif

# Embedding the GStreamer elements: a pipeline, a target added by signal,
# the per-frame "templatetrack" messages (track-app.py does it in Python).
if gst_found
  track_app_exe = executable('track-app', 'track-app.c',
    dependencies : [gst_dep])
endif
