# libFuzzer targets for libtrack's entry points (-Dfuzz=enabled, clang
# only).  .ci/fuzz builds them with AddressSanitizer and
# UndefinedBehaviorSanitizer and runs each on a copy of corpus/<name>/.
if cc.get_id() != 'clang'
  error('-Dfuzz=enabled needs clang (CC=clang): libFuzzer is part of it')
endif
fuzz_args = ['-fsanitize=fuzzer']
# A test program without main(): libFuzzer brings its own.
fuzz_probe = '''#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { return d && n ? 0 : 0; }
'''
if not cc.links(fuzz_probe, args : fuzz_args, name : 'libFuzzer')
  error('clang cannot link -fsanitize=fuzzer: install libclang-rt-14-dev')
endif

foreach name : ['sad', 'extract', 'servo', 'pantilt', 'traffic', 'targets',
    'detect', 'assoc']
  exe = executable('fuzz-' + name, 'fuzz-' + name + '.c',
    c_args : fuzz_args,
    link_args : fuzz_args,
    # fuzz-pantilt checks the law's pulses against lt-servo.h's range.
    dependencies : (name in ['servo', 'pantilt'] ?
      [libtrack_servo_internal_dep] : []) + [libtrack_internal_dep, m_dep])
  # meson test --suite fuzz replays the seed corpus once (-runs=0 runs
  # every input it loads and stops); .ci/fuzz does the timed fuzzing.
  test('fuzz-' + name, exe,
    args : ['-runs=0', meson.current_source_dir() / 'corpus' / name],
    suite : 'fuzz')
endforeach

# templatetrack's handling of upstream ROI metadata, through GstHarness and
# the plugin built here (so the fuzz build needs -Dgst=enabled; .ci/fuzz
# sets it).  The target finds the plugin and keeps its registry in the
# build directory by itself, so that a crash file replays with
# build-fuzz/fuzz/fuzz-roi FILE alone.
if gst_found and gstcheck_dep.found()
  exe = executable('fuzz-roi', 'fuzz-roi.c',
    c_args : fuzz_args + [
      '-DLT_FUZZ_PLUGIN_DIR="@0@"'.format(gst_plugin_build_dir),
      '-DLT_FUZZ_REGISTRY="@0@"'.format(meson.current_build_dir() / 'registry-roi.bin'),
    ],
    link_args : fuzz_args,
    dependencies : [gst_dep, gstvideo_dep, gstcheck_dep, m_dep])
  test('fuzz-roi', exe,
    args : ['-runs=0', meson.current_source_dir() / 'corpus' / 'roi'],
    suite : 'fuzz', depends : gst_plugin)
endif
