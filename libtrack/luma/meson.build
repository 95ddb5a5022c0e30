# Luma of RGB-family rows: lt_image_to_gray and the C reference in
# libtrack, one static library per SIMD kernel set (AVX-512 CPUs run the
# AVX2 kernel: see kernels.c).
lt_sources += files('luma.c', 'luma_c.c')
foreach set, flags : simd_args
  if set != 'avx512'
    lt_simd_libs += static_library('luma-' + set, 'luma_' + set + '.c',
      include_directories : lt_inc,
      c_args : lt_c_args + flags,
      gnu_symbol_visibility : 'hidden',
      pic : true)
  endif
endforeach
