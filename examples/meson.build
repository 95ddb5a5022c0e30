executable('track-synthetic', 'track-synthetic.c',
  include_directories : synth_inc,
  link_with : synth_lib,
  dependencies : [libtrack_dep, m_dep])
