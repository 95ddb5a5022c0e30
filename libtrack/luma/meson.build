# Luma of RGB-family rows: the C reference and the choice of kernel in
# libtrack, one static library per SIMD kernel set (AVX-512 CPUs run the
# AVX2 kernel).
lt_sources += files('luma_c.c')
foreach set, flags : simd_args
  if set != 'avx512'
    lt_simd_libs += static_library('luma-' + set, 'luma_' + set + '.c',
      include_directories : lt_inc,
      c_args : lt_c_args + flags,
      gnu_symbol_visibility : 'hidden',
      pic : true)
  endif
endforeach
