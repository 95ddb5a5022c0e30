# Benchmarks: not tests.  Each prints its figures side by side with its
# OpenCV peer measured in the same run, as ratios.  bench/run builds and runs
# them all.
# Deterministic test frames, for the tests and examples as well.
synth_lib = static_library('lt-synth', 'synth.c')
synth_inc = include_directories('.')

if opencv_dep.found() and get_option('bench').allowed()
  bench_common = static_library('bench-common', 'bench-common.c',
    include_directories : lt_inc)
  foreach name : ['bench-sad', 'bench-extract']
    executable(name, name + '.cpp',
      link_with : bench_common,
      dependencies : [libtrack_internal_dep, opencv_dep])
  endforeach
endif
