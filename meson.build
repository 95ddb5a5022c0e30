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

# OpenCV is an independent oracle in tests and a peer in benchmarks, never
# a dependency of libtrack.
if have_cpp
  opencv_dep = dependency('opencv4', required : get_option('opencv'))
else
  opencv_dep = dependency('', required : false)
endif
cmocka_dep = dependency('cmocka', required : get_option('tests'))

subdir('bench')
subdir('examples')
if cmocka_dep.found()
  subdir('tests')
endif

summary({
  'SIMD kernels' : simd_summary,
  'OpenCV oracle / peer' : opencv_dep.found(),
  'tests' : cmocka_dep.found(),
}, section : 'libtrack')
