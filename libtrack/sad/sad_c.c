/* libtrack: the C reference SAD map kernel, the definition of the right
 * answer for every SIMD twin. */
#include <stdlib.h>

#include "sad-private.h"

void
lt_sad_map_c(const uint8_t *src, ptrdiff_t src_stride, const uint8_t *tmpl,
             ptrdiff_t tmpl_stride, int tw, int th, int cols, int rows,
             uint32_t *map, ptrdiff_t map_stride)
{
    for (int j = 0; j < rows; j++) {
        for (int i = 0; i < cols; i++) {
            const uint8_t *p = src + j * src_stride + i;
            uint32_t sad = 0;

            for (int y = 0; y < th; y++)
                for (int x = 0; x < tw; x++)
                    sad += (uint32_t)abs(p[y * src_stride + x] -
                                         tmpl[y * tmpl_stride + x]);
            map[j * map_stride + i] = sad;
        }
    }
}
