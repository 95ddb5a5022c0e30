/* libtrack plugin: the output files of the elements (templatetrack's
 * tracks and statistics, pantiltsink's command log).  Every write and
 * flush is checked; the first one that fails is kept with its errno, taken
 * at that call, and reported once as an element error that names the file
 * and says what went wrong ("No space left on device").  After a failure
 * nothing more is written to that file. */
#ifndef GST_LT_FILE_H
#define GST_LT_FILE_H

#include <stdio.h>

#include <gst/gst.h>

G_BEGIN_DECLS

typedef struct {
  FILE *f;                      /* NULL: not open */
  gchar *path;
  gint error;                   /* errno of the first failure, 0 if none */
  gboolean reported;            /* that failure was posted */
} GstLtFile;

/* Opens path for writing (truncating it); an error on element's bus
 * ("Could not open file \"%s\" for writing.") and FALSE if it cannot. */
gboolean gst_lt_file_open (GstLtFile * file, GstElement * element,
    const gchar * path);

/* Formatted output; a failure is kept for gst_lt_file_check. */
void gst_lt_file_printf (GstLtFile * file, const gchar * format, ...)
    G_GNUC_PRINTF (2, 3);

/* Writes out what stdio holds (nothing if not open). */
void gst_lt_file_flush (GstLtFile * file);

/* FALSE if a write or flush has failed; the first time, posts the error on
 * element's bus (RESOURCE NO_SPACE_LEFT for a full disk, else WRITE). */
gboolean gst_lt_file_check (GstLtFile * file, GstElement * element);

/* Flushes and closes (nothing if not open), then gst_lt_file_check. */
gboolean gst_lt_file_close (GstLtFile * file, GstElement * element);

/* Closes without a word (finalize), and forgets the path. */
void gst_lt_file_clear (GstLtFile * file);

G_END_DECLS

#endif
