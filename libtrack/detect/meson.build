# The plain-C half of the learned detector (decoding of output tensors,
# non-maximum suppression, letterbox and tiles) and polygon regions of
# interest.  No kernels: nothing here is hot enough for SIMD twins.
lt_sources += files('decode.c', 'nms.c', 'tiles.c', 'roi.c')
