# The SAD search: the driver and C reference in libtrack, one static library
# per SIMD kernel set, each with its own flags.
lt_sources += files('sad.c', 'sad_c.c')
foreach set, flags : simd_args
  lt_simd_libs += static_library('sad-' + set, 'sad_' + set + '.c',
    include_directories : lt_inc,
    c_args : lt_c_args + flags,
    gnu_symbol_visibility : 'hidden',
    pic : true)
endforeach
