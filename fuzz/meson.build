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

foreach name : ['sad', 'extract', 'servo', 'pantilt', 'traffic']
  exe = executable('fuzz-' + name, 'fuzz-' + name + '.c',
    c_args : fuzz_args,
    link_args : fuzz_args,
    dependencies : [libtrack_internal_dep, m_dep])
  # meson test --suite fuzz replays the seed corpus once (-runs=0 runs
  # every input it loads and stops); .ci/fuzz does the timed fuzzing.
  test('fuzz-' + name, exe,
    args : ['-runs=0', meson.current_source_dir() / 'corpus' / name],
    suite : 'fuzz')
endforeach
