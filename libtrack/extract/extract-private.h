/* libtrack: the extraction module's internals: the saturation-mask kernels
 * and their contract, the bit-plane morphology and the run-based labeller
 * that lt_extract() chains, and the scalar pixel test every kernel's tail
 * shares.  Not installed.
 *
 * Bit planes: a binary image of width x height is stored as height rows of
 * lt_bits_words(width) uint64_t words; pixel x of a row is bit x % 64 of
 * word x / 64.  Bits past the width in a row's last word are always 0.
 */
#ifndef LIBTRACK_EXTRACT_PRIVATE_H
#define LIBTRACK_EXTRACT_PRIVATE_H

#include <stddef.h>
#include <stdint.h>

#include "lt-private.h"

/* The saturation test threshold in 1/256 units, 0..256, from a threshold in
 * [0, 1]: round half up, so that q / 256 maps to q exactly. */
int lt_saturation_q(double threshold);

/* The exact test of lt-extract.h: (sum - 3 min) * 256 > q * sum.  Black
 * (sum 0) never passes.  Every kernel gives exactly this answer. */
static inline bool
lt_sat_pass(unsigned a, unsigned b, unsigned c, unsigned q)
{
    unsigned mn = a < b ? a : b, sum = a + b + c;

    mn = mn < c ? mn : c;
    return (sum - 3 * mn) * 256 > q * sum;
}

/* A mask kernel: sets bit x of bits[] for each of the width pixels of one
 * row of format fmt (an RGB-family format) that passes lt_sat_pass() with
 * q, and clears every other bit of the lt_bits_words(width) words.  Reads
 * src[0 .. width * bpp - 1] and nothing else, even inside a vector load.
 * width is >= 1, q is 0..256.  The test is symmetric in R, G and B, so a
 * kernel only needs to know the pixel size and where the ignored byte is. */
typedef void (*lt_satmask_fn)(const uint8_t *src, int width, lt_format fmt,
                              int q, uint64_t *bits);

void lt_satmask_row_c(const uint8_t *src, int width, lt_format fmt, int q,
                      uint64_t *bits);
void lt_satmask_row_sse2(const uint8_t *src, int width, lt_format fmt, int q,
                         uint64_t *bits);
void lt_satmask_row_avx2(const uint8_t *src, int width, lt_format fmt, int q,
                         uint64_t *bits);
void lt_satmask_row_avx512(const uint8_t *src, int width, lt_format fmt,
                           int q, uint64_t *bits);
void lt_satmask_row_neon(const uint8_t *src, int width, lt_format fmt, int q,
                         uint64_t *bits);

/* Pixels of the same row that the scalar tail of a kernel handles: from
 * pixel x0 to width - 1, setting bits only (the words were cleared). */
void lt_satmask_tail(const uint8_t *src, int x0, int width, lt_format fmt,
                     int q, uint64_t *bits);

/* The reciprocals that turn the saturation image's division into a
 * multiplication, one per sum of R + G + B. */
#define LT_SAT_RECIP_SIZE 766
void lt_saturation_recip(uint32_t recip[LT_SAT_RECIP_SIZE]);

/* dst[x] = round(255 * S) for one row (lt-extract.h defines the rounding),
 * with recip from lt_saturation_recip(). */
void lt_saturation_row_c(const uint8_t *src, int width, lt_format fmt,
                         const uint32_t *recip, uint8_t *dst);

/* True if the byte ranges [a, a + alen) and [b, b + blen) share a byte. */
static inline bool
lt_ranges_overlap(const uint8_t *a, size_t alen, const uint8_t *b,
                  size_t blen)
{
    return a < b + blen && b < a + alen;
}

/* ---- bit planes ---- */

static inline int
lt_bits_words(int width)
{
    return (width + 63) / 64;
}

/* Expands one row of bits to 0 / 255 bytes. */
void lt_bits_to_bytes(const uint64_t *bits, int width, uint8_t *dst);

/* Scratch for the bit morphology of a width x height plane with a square of
 * radius up to r: lt_bits_morph_scratch_words() words. */
size_t lt_bits_morph_scratch_words(int width, int height, int r);

/* dst = dilation (erode = false) or erosion (erode = true) of src by the
 * (2 r + 1)-square, pixels outside ignored.  src and dst are distinct planes;
 * scratch holds lt_bits_morph_scratch_words(width, height, r) words. */
void lt_bits_morph(const uint64_t *src, uint64_t *dst, int width, int height,
                   int r, bool erode, uint64_t *scratch);

/* ---- labelling ---- */

/* A component's box and area while labelling; slot is where its moments
 * go (>= 0), or LT_SLOT_DROPPED / LT_SLOT_UNSLOTTED. */
typedef struct {
    uint16_t x0, x1, y0, y1; /* inclusive */
    int32_t area;
    int32_t slot;
} lt_comp;

#define LT_SLOT_DROPPED (-1)   /* rejected by the size filter */
#define LT_SLOT_UNSLOTTED (-2) /* kept, but past the detection cap */

/* Runs of set pixels, numbered in raster order, joined by union-find into
 * 8-connected components.  Every array is allocated up front for at most
 * max_runs runs (and as many components), so labelling never allocates. */
typedef struct {
    int width, height;
    int max_runs;
    uint16_t *x0, *x1;   /* run r covers x0[r] .. x1[r] of its row */
    int32_t *parent;     /* union-find; then the run's label, 1-based */
    int32_t *row_start;  /* runs of row y: row_start[y] .. row_start[y+1]-1 */
    lt_comp *comps;
    int nruns, ncomps;
} lt_labeller;

/* The most runs a width x height image can have: ceil(width / 2) a row. */
int64_t lt_labeller_worst_runs(int width, int height);

/* Allocates for max_runs runs; LT_OK or LT_ERROR_NO_MEMORY. */
int lt_labeller_init(lt_labeller *lb, int width, int height, int max_runs);
void lt_labeller_release(lt_labeller *lb);

/* Labels a bit plane / a GRAY8 image (non-zero = set): finds the runs, joins
 * them, numbers the components in raster order of their first pixel and
 * fills comps[] (boxes and areas; slot = LT_SLOT_DROPPED).  The image must
 * have at most max_runs runs.  Returns the component count. */
int lt_labeller_run_bits(lt_labeller *lb, const uint64_t *plane);
int lt_labeller_run_bytes(lt_labeller *lb, const uint8_t *src, int stride);

/* Runs of set pixels in a GRAY8 image (to size a labeller exactly). */
int64_t lt_count_runs_bytes(const uint8_t *src, int stride, int width,
                            int height);

/* Sums of x and of y over the pixels of every component with slot >= 0,
 * into sx[slot], sy[slot] (nslots entries, zeroed here). */
void lt_labeller_moments(const lt_labeller *lb, int64_t *sx, int64_t *sy,
                         int nslots);

/* An lt_blob from a component and its moments. */
void lt_comp_to_blob(const lt_comp *c, int64_t sx, int64_t sy, lt_blob *out);

#endif /* LIBTRACK_EXTRACT_PRIVATE_H */
