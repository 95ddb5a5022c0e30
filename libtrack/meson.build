# libtrack: the plain-C library.  Every SIMD kernel file is built as its own
# static library with its own flags (as pixman does), and dispatch happens at
# run time, so one binary runs on any CPU of its architecture.

lt_inc = include_directories('include', '.')

# Kernel sets this build can carry, with the flags each file needs.
simd_args = {}
simd_opt = get_option('simd')
if not simd_opt.disabled()
  if host_cpu == 'x86_64'
    foreach set, flags : {
        'sse2' : ['-msse2'],
        'avx2' : ['-mavx2'],
        'avx512' : ['-mavx512f', '-mavx512bw', '-mavx512vl'],
      }
      if cc.has_multi_arguments(flags)
        simd_args += { set : flags }
      endif
    endforeach
  elif host_cpu == 'aarch64'
    simd_args += { 'neon' : [] }
  endif
endif
if simd_opt.enabled() and simd_args.keys().length() == 0
  error('-Dsimd=enabled, but this compiler or CPU family has no SIMD kernels')
endif
simd_summary = simd_args.keys().length() > 0 ? ', '.join(simd_args.keys()) : 'none (C only)'

conf = configuration_data()
conf.set_quoted('LT_VERSION', meson.project_version())
foreach set : ['sse2', 'avx2', 'avx512', 'neon']
  conf.set('LT_HAVE_' + set.to_upper(), simd_args.has_key(set) ? 1 : 0)
endforeach
configure_file(output : 'lt-config.h', configuration : conf)
lt_config_inc = include_directories('.')

lt_c_args = ['-DLT_BUILDING_LIBTRACK']

lt_sources = files(
  'common.c',
  'cpu.c',
  'kernels.c',
  'template.c',
  'tracker.c',
  'assign.c',
  'associate.c',
  'pantilt.c',
  'traffic.c',
  'targets.c',
)
# Each concern's folder appends its sources to lt_sources and its SIMD
# kernel libraries to lt_simd_libs.
lt_simd_libs = []
subdir('sad')
subdir('extract')
subdir('luma')
subdir('detect')

lt_public_headers = files(
  'include/libtrack/libtrack.h',
  'include/libtrack/lt-common.h',
  'include/libtrack/lt-simd.h',
  'include/libtrack/lt-sad.h',
  'include/libtrack/lt-assign.h',
  'include/libtrack/lt-tracker.h',
  'include/libtrack/lt-extract.h',
  'include/libtrack/lt-pantilt.h',
  'include/libtrack/lt-traffic.h',
  'include/libtrack/lt-targets.h',
  'include/libtrack/lt-detect.h',
  'include/libtrack/lt-roi.h',
)
install_headers(lt_public_headers, subdir : 'libtrack')

# Tests link the internal static library, which reaches the kernels by name;
# everyone else gets the shared library, which exports only LT_API symbols.
libtrack_internal = static_library('track-internal', lt_sources,
  include_directories : lt_inc,
  c_args : lt_c_args,
  link_whole : lt_simd_libs,
  dependencies : [m_dep],
  gnu_symbol_visibility : 'hidden',
  pic : true)

libtrack = library('track',
  link_whole : libtrack_internal,
  dependencies : [m_dep],
  gnu_symbol_visibility : 'hidden',
  version : meson.project_version(),
  install : true)

libtrack_dep = declare_dependency(link_with : libtrack,
  include_directories : include_directories('include'),
  dependencies : [m_dep])
libtrack_internal_dep = declare_dependency(link_with : libtrack_internal,
  include_directories : lt_inc,
  dependencies : [m_dep])
meson.override_dependency('libtrack', libtrack_dep)

pkg = import('pkgconfig')
pkg.generate(libtrack,
  name : 'libtrack',
  description : 'Vision tracking for small unmanned aircraft',
  subdirs : [])
