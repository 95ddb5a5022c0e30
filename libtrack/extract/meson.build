# Vehicle extraction: the chain, the morphology, the labeller and the C
# reference saturation kernels in libtrack; one static library per SIMD
# kernel set, each with its own flags.
lt_sources += files('extract.c', 'saturation_c.c', 'morph.c', 'label.c')
foreach set, flags : simd_args
  lt_simd_libs += static_library('extract-' + set, 'saturation_' + set + '.c',
    include_directories : lt_inc,
    c_args : lt_c_args + flags,
    gnu_symbol_visibility : 'hidden',
    pic : true)
endforeach
