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
            const uint8_t *t = tmpl;
            uint32_t sad = 0;

            /* Row pointers rather than y * stride: fewer live registers,
             * which GCC's vectorised inner loop needs with tw and th. */
            for (int y = 0; y < th; y++, p += src_stride, t += tmpl_stride)
                for (int x = 0; x < tw; x++)
                    sad += (uint32_t)abs(p[x] - t[x]);
            map[j * map_stride + i] = sad;
        }
    }
}
