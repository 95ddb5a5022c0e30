# libtrack-dnn (lt-dnn.h): the detector's forward pass through OpenCV's DNN
# module, C++ behind a C API, built only where OpenCV and its dnn module are
# found.  A static library of its own, linked by the plugin (vehicledetect)
# and the benchmarks; libtrack itself never links it.
lt_dnn_dep = dependency('', required : false)
if opencv_dep.found() and meson.get_compiler('cpp').has_header(
    'opencv2/dnn.hpp', dependencies : opencv_dep)
  lt_dnn_lib = static_library('track-dnn', 'dnn.cpp',
    dependencies : [libtrack_dep, opencv_dep],
    gnu_symbol_visibility : 'hidden',
    pic : true)
  lt_dnn_dep = declare_dependency(link_with : lt_dnn_lib,
    include_directories : include_directories('.'),
    dependencies : [libtrack_dep, opencv_dep])
endif
